#pragma once
// The effective bending rigidity of the discretised membrane: kappa_eff / kappa measured from
// the thermal fluctuation spectrum of quasi-spherical vesicles (Milner–Safran fit over
// l = 3..7, scripts/validate_bending_rigidity.py; table and conditions in docs/physics.md §6).
#include <optional>

namespace mpcflow::analysis {
struct KappaRatio {
  double ratio, error;  // kappa_eff / kappa and its standard error
};
// The measured ratio for a membrane of `vertices` vertices and `area` at input rigidity kappa:
// only at a measured N (exactly), at the measured triangle area area / (2N - 4) = 407 / 996
// (within 5%: the bond length ~1 a and k_area = 4000 of the measurements), and for kappa inside
// the measured range there, linear in kappa between the two nearest measured values (error: the
// larger of theirs); nullopt elsewhere.
std::optional<KappaRatio> measured_kappa_ratio(int vertices, double area, double kappa);
}  // namespace mpcflow::analysis
