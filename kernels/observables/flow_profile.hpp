#pragma once
// Binned flow profile across the channel: particle count and sum of v_z per bin of the
// transverse coordinate q (radius from the axis in a cylinder, y in a slit), bins of width
// dq from q = 0. One thread per particle; per-thread bin copies (ScatterView duplicates on
// host backends, atomics on devices). Traffic per particle: r (2 Real), v_z (1 Real).
#include <Kokkos_ScatterView.hpp>
#include "kernels/common/types.hpp"

namespace mpcflow::observables {
enum class ProfileAxis { radial, y };

template <class Real> struct ProfileGeometry {
  ProfileAxis axis;
  Real cx, cy;  // cylinder axis (radial profile)
  Real dq;      // bin width
};

// bins(k, 0) += count, bins(k, 1) += sum of v_z; bins is a View<double*[2]>.
template <class Real, class Exec, class Bins>
void flow_profile(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v,
                  const ProfileGeometry<Real>& geom, Bins bins) {
  Kokkos::Experimental::ScatterView<typename Bins::data_type, typename Bins::array_layout, Exec> sv(bins);
  const ProfileGeometry<Real> g = geom;
  const int nb = int(bins.extent(0));
  Kokkos::parallel_for(
      MPCFLOW_LABEL("observables::flow_profile"), Kokkos::RangePolicy<Exec>(exec, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(const int i) {
        Real q;
        if (g.axis == ProfileAxis::radial) {
          const Real dx = x(i, 0) - g.cx, dy = x(i, 1) - g.cy;
          q = math::sqrt(dx * dx + dy * dy);
        } else {
          q = x(i, 1);
        }
        int k = int(q / g.dq);
        k = k < 0 ? 0 : (k >= nb ? nb - 1 : k);
        auto acc = sv.access();
        acc(k, 0) += 1.0;
        acc(k, 1) += double(v(i, 2));
      });
  Kokkos::Experimental::contribute(exec, bins, sv);
}
}  // namespace mpcflow::observables
