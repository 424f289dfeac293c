#pragma once
// Axisymmetric flow field in a frame that moves along the axis with a reference point z_ref
// (the vesicle's centre of mass: the paper's Fig. 5): per bin of (r, zeta), r the distance
// from the cylinder axis and zeta = z - z_ref taken by minimum image into [-Lz/2, Lz/2), the
// particle count, sum v_r and sum v_z. Bin (ir, iz) is row iz * n_r + ir of a View<double*[3]>;
// r and zeta outside the grid are clamped into the edge bins (r beyond n_r dr only outside the
// capillary, which holds no particles). One thread per particle, per-thread bin copies
// (ScatterView duplicates on host backends, atomics on devices), as in flow_profile.hpp.
// Traffic per particle: r (3 Real), v (3 Real).
#include <Kokkos_ScatterView.hpp>
#include "kernels/common/types.hpp"

namespace mpcflow::observables {
// Geometry in double whatever the particles' precision, so that a float and a double run put
// the same particle into the same bin.
struct FieldGeometry {
  double cx, cy;  // cylinder axis
  double dr, dz;  // bin sizes
  double lz;      // periodic length along z
  int n_r, n_z;
};

// Bin index of a point, or the clamped edge bin.
KOKKOS_INLINE_FUNCTION int field_bin(const FieldGeometry& g, double r, double zeta) {
  int ir = int(r / g.dr), iz = int(math::floor((zeta + 0.5 * g.lz) / g.dz));
  ir = ir < 0 ? 0 : (ir >= g.n_r ? g.n_r - 1 : ir);
  iz = iz < 0 ? 0 : (iz >= g.n_z ? g.n_z - 1 : iz);
  return iz * g.n_r + ir;
}

// bins(k, 0) += count, bins(k, 1) += sum v_r, bins(k, 2) += sum v_z.
template <class Real, class Exec, class Bins>
void flow_field(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v,
                const FieldGeometry& geom, double z_ref, Bins bins) {
  Kokkos::Experimental::ScatterView<typename Bins::data_type, typename Bins::array_layout, Exec> sv(bins);
  const FieldGeometry g = geom;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("observables::flow_field"), Kokkos::RangePolicy<Exec>(exec, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(const int i) {
        const double dx = double(x(i, 0)) - g.cx, dy = double(x(i, 1)) - g.cy, r = math::sqrt(dx * dx + dy * dy);
        double zeta = double(x(i, 2)) - z_ref;
        zeta -= g.lz * math::floor(zeta / g.lz + 0.5);
        const double vr = r > 0.0 ? (dx * double(v(i, 0)) + dy * double(v(i, 1))) / r : 0.0;
        const int k = field_bin(g, r, zeta);
        auto acc = sv.access();
        acc(k, 0) += 1.0;
        acc(k, 1) += vr;
        acc(k, 2) += double(v(i, 2));
      });
  Kokkos::Experimental::contribute(exec, bins, sv);
}
}  // namespace mpcflow::observables
