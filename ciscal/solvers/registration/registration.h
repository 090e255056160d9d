#ifndef CISCAL_SOLVERS_REGISTRATION_H_
#define CISCAL_SOLVERS_REGISTRATION_H_

#include <string>

#include "ciscal/core/point_cloud.h"

namespace ciscal {

// The closed-form registration methods, selectable by name in the apps.
enum class RegistrationMethod { kHorn, kSvd };

// "horn" or "svd"; throws InputError listing the valid names otherwise.
RegistrationMethod ParseRegistrationMethod(const std::string& name);
const char* RegistrationMethodName(RegistrationMethod method);

// Dispatches to RegisterHorn or RegisterSvd.
Rigid3 Register(RegistrationMethod method, const PointCloud& from,
                const PointCloud& to);

}  // namespace ciscal

#endif  // CISCAL_SOLVERS_REGISTRATION_H_
