#pragma once
// Leak trace (debug option run.leak_trace, docs/physics.md §7 "Leak causes"): in a coupled run
// the leak check runs every step, and every particle whose label disagrees with a fresh
// point-in-mesh test at the end of a step is recorded with what a replay of that step needs:
// its position and velocity before the stream and after it, the bounce-back hits the kernel
// recorded for it, and the whole membrane (vertex positions x0 at the start and x1 at the end of
// the step, triangles before and after the flip sweep), the box, h, g and the wall. One JSON
// object per step with leaks, one a line, in DIR/leak_trace.jsonl; tests/leak_replay.cpp
// classifies the causes. Costs a copy of the solvent's x, v per step and a full labelling: a
// diagnostic, not for production runs (the leak check itself runs only on steps with a leak).
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "kernels/coupling/leak_check.hpp"
#include "kernels/coupling/membrane_bounce_back.hpp"
#include "src/io/atomic_file.hpp"

namespace mpcflow {
struct LeakTraceSetup {
  double lx, ly, lz, cell, h, g;
  std::string wall;  // "none" | "cylinder" | "slit"
  double radius, width;
};

template <class Real, class Exec, class Small> class LeakTrace {
  using Tri = Kokkos::View<int* [3], Kokkos::LayoutRight, typename Small::memory_space>;

 public:
  explicit LeakTrace(const LeakTraceSetup& s) : setup_(s) {}

  // Before the stream: the solvent's state and the triangles the bounce-back will use.
  void before_stream(const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v, const Tri& tri) {
    if (x_.extent(0) != x.extent(0)) {
      x_ = Vec3View<Real, Exec>("leak_trace::x", x.extent(0));
      v_ = Vec3View<Real, Exec>("leak_trace::v", x.extent(0));
    }
    if (tri_.extent(0) != tri.extent(0)) tri_ = Tri("leak_trace::tri", tri.extent(0));
    Kokkos::deep_copy(x_, x);
    Kokkos::deep_copy(v_, v);
    Kokkos::deep_copy(tri_, tri);
  }

  // After the step (before the leak check puts anything back): the particles within a of a
  // membrane's bin box (`near`, at x1) whose label disagrees with a fresh point-in-mesh test
  // (further ones cannot have crossed in this step). Returns how many were recorded.
  template <class HitBuffer>
  int after_step(int64_t step, const View1<int, Exec>& label, const Vec3View<Real, Exec>& x,
                 const coupling::MeshInside<Real, Exec>& inside, const coupling::TriangleBins<Real, Exec>& near,
                 const HitBuffer& hits, const Vec3View<Real, Small>& x0, const Vec3View<Real, Small>& x1, const Tri& tri) {
    if (fresh_.extent(0) != label.extent(0)) fresh_ = View1<int, Exec>("leak_trace::fresh", label.extent(0));
    const auto fresh = fresh_;
    Kokkos::parallel_for(
        "leak_trace::labels", Kokkos::RangePolicy<Exec>(0, int(x.extent(0))), KOKKOS_LAMBDA(const int i) {
          const Vec3<Real> p = load3(x, i);
          bool close = false;
          for (int m = 0; m < near.n_membranes; ++m) close = close || near.meets_box(m, p, Vec3<Real>{1, 1, 1});
          fresh(i) = close ? inside(p) : label(i);
        });
    const auto lab = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), label);
    const auto now = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), fresh);
    std::vector<int> wrong;
    for (size_t i = 0; i < lab.extent(0); ++i)
      if (lab(i) != now(i)) wrong.push_back(int(i));
    if (wrong.empty()) return 0;
    const auto xs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), x_);
    const auto vs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v_);
    const auto xe = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), x);
    const auto key = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hits.key);
    const auto ht = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hits.tri);
    const auto hw = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hits.w);
    const auto stats = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hits.stats);
    const int n_hits = stats(0) < int(key.extent(0)) ? stats(0) : int(key.extent(0));
    auto vec = [](const auto& v, int i) { return std::vector<double>{double(v(i, 0)), double(v(i, 1)), double(v(i, 2))}; };
    auto all3 = [](const auto& dev) {
      const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), dev);
      std::vector<double> out;
      for (size_t i = 0; i < h.extent(0); ++i)
        for (int d = 0; d < 3; ++d) out.push_back(double(h(i, d)));
      return out;
    };
    auto tris = [](const auto& dev) {
      const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), dev);
      std::vector<int> out;
      for (size_t i = 0; i < h.extent(0); ++i)
        for (int d = 0; d < 3; ++d) out.push_back(h(i, d));
      return out;
    };
    nlohmann::json j;
    j["step"] = step;
    j["box"] = {setup_.lx, setup_.ly, setup_.lz};
    j["cell"] = setup_.cell;
    j["h"] = setup_.h;
    j["g"] = setup_.g;
    j["wall"] = {{"type", setup_.wall}, {"radius", setup_.radius}, {"width", setup_.width}};
    j["precision"] = sizeof(Real) == 4 ? "float" : "double";
    j["hit_stats"] = {stats(0), stats(1), stats(2)};
    j["x0"] = all3(x0);
    j["x1"] = all3(x1);
    j["tri_pre"] = tris(tri_);
    j["tri_post"] = tris(tri);
    nlohmann::json leaks = nlohmann::json::array();
    for (const int i : wrong) {
      nlohmann::json hl = nlohmann::json::array();
      for (int k = 0; k < n_hits; ++k)
        if (key(k) / 64 == i) hl.push_back({key(k) % 64, ht(k), hw(k, 0), hw(k, 1), hw(k, 2)});
      leaks.push_back({{"i", i}, {"label", lab(i)}, {"side", now(i)}, {"r0", vec(xs, i)}, {"u0", vec(vs, i)},
                       {"r1", vec(xe, i)}, {"hits", hl}});
    }
    j["leaks"] = leaks;
    out_ << j.dump() << '\n';
    ++records_;
    return int(wrong.size());
  }

  void write(const std::string& dir) const { io::write_file_atomic(dir + "/leak_trace.jsonl", out_.str()); }
  int records() const { return records_; }

 private:
  LeakTraceSetup setup_;
  Vec3View<Real, Exec> x_, v_;
  View1<int, Exec> fresh_;
  Tri tri_;
  std::ostringstream out_;
  int records_ = 0;
};
}  // namespace mpcflow
