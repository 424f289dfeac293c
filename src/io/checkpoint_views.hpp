#pragma once
// Kokkos Views in and out of a checkpoint: copied through a host mirror, stored in the View's
// own layout (a Vec3View, LayoutLeft: all x, then all y, then all z).
#include <Kokkos_Core.hpp>
#include "src/io/checkpoint.hpp"

namespace mpcflow::io {
template <class View> void put_view(CheckpointWriter& w, const std::string& name, const View& v) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  w.put(name, h.data(), h.span());
}

// Into a View of the right size: a different size means the checkpoint is of another system.
template <class View> void get_view(const CheckpointReader& r, const std::string& name, const View& v) {
  auto h = Kokkos::create_mirror_view(v);
  r.get_into(name, h.data(), h.span());
  Kokkos::deep_copy(v, h);
}

// A 1-D View sized by the checkpoint (arrays whose length the state does not fix: the spring
// network, empty until an RBC's network is frozen).
template <class View> View get_view_sized(const CheckpointReader& r, const std::string& name, const std::string& label) {
  static_assert(View::rank == 1, "get_view_sized is for 1-D Views");
  const size_t n = r.count(name);
  if (n == 0) return View();
  View v(label, n);
  get_view(r, name, v);
  return v;
}
}  // namespace mpcflow::io
