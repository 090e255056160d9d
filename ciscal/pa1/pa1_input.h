#ifndef CISCAL_PA1_PA1_INPUT_H_
#define CISCAL_PA1_PA1_INPUT_H_

#include <string>
#include <vector>

#include "ciscal/core/pa1_io.h"

namespace ciscal {

// The four input files of a PA1 data set.
struct Pa1Input {
  CalBody calbody;
  std::vector<CalFrame> calreadings;
  EmPivot empivot;
  std::vector<OptFrame> optpivot;
};

// Reads <root>-calbody.txt, -calreadings.txt, -empivot.txt, -optpivot.txt
// and checks that their marker counts agree (InputError naming the file).
Pa1Input ReadPa1Input(const std::string& file_root);

}  // namespace ciscal

#endif  // CISCAL_PA1_PA1_INPUT_H_
