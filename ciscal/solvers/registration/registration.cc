#include "ciscal/solvers/registration/registration.h"

#include "ciscal/core/error.h"
#include "ciscal/solvers/registration/horn_registration.h"
#include "ciscal/solvers/registration/svd_registration.h"

namespace ciscal {

RegistrationMethod ParseRegistrationMethod(const std::string& name) {
  if (name == "horn") return RegistrationMethod::kHorn;
  if (name == "svd") return RegistrationMethod::kSvd;
  throw InputError("unknown registration method \"" + name +
                   "\"; valid: horn, svd");
}

const char* RegistrationMethodName(RegistrationMethod method) {
  return method == RegistrationMethod::kHorn ? "horn" : "svd";
}

Rigid3 Register(RegistrationMethod method, const PointCloud& from,
                const PointCloud& to) {
  return method == RegistrationMethod::kHorn ? RegisterHorn(from, to)
                                             : RegisterSvd(from, to);
}

}  // namespace ciscal
