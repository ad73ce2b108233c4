#pragma once
// The synthetic demonstrations of the mocap tests: the thesis's four test motions (3.5.2:
// translation-translation, translation-rotation, translation-rotation-translation,
// translation-"random movements"), a pure rotation about a fixed axis, a turn about a pivot and
// a corner without a stop, plus the three template motions of 3.3.3, all under the same tracker
// noise (TrackerNoise's default: FASTRAK's 0.08 cm and 0.15 degrees RMS).
//
// Speeds are those of deliberate hand motions: translations of 25-32 cm in 1 s, rotations of
// 70-90 degrees in 1-1.5 s, 50 ms acceleration ramps, and 0.3 s stops ("connecting motions",
// 3.5.2) between motions of different kinds.

#include <string>
#include <vector>

#include "agp/core/random.hpp"
#include "agp/mocap/calibration.hpp"
#include "agp/mocap/synthetic.hpp"

namespace agp::test {

struct NamedMotion {
  std::string name;
  SyntheticMotion motion;
};

inline std::vector<NamedMotion> thesis_motions(double fps, std::uint64_t seed) {
  std::vector<NamedMotion> out;
  const auto add = [&](const char* name, SyntheticMotion m) {
    out.push_back({name, std::move(m)});
  };
  {
    SyntheticMotion m(fps);
    m.hold(0.5)
        .translate(Vec3(0.3, 0, 0), 1.0)
        .hold(0.3)
        .translate(Vec3(0, 0.25, 0.1), 1.0)
        .hold(0.5);
    add("translation-translation", m);
  }
  {
    SyntheticMotion m(fps);
    m.hold(0.5)
        .translate(Vec3(0.3, 0.05, 0), 1.0)
        .hold(0.3)
        .rotate(Vec3(0, 0, 1), 1.57, 1.0)
        .hold(0.5);
    add("translation-rotation", m);
  }
  {
    SyntheticMotion m(fps);
    m.hold(0.5)
        .translate(Vec3(0.3, 0.05, 0), 1.0)
        .hold(0.3)
        .rotate(Vec3(1, 0, 0.3), 1.2, 1.0)
        .hold(0.3)
        .translate(Vec3(0, -0.2, 0.15), 1.0)
        .hold(0.5);
    add("translation-rotation-translation", m);
  }
  {
    Rng rng = Rng::derive(seed, 1);
    SyntheticMotion m(fps);
    m.hold(0.5).translate(Vec3(0.3, 0.05, 0), 1.0).hold(0.3).wander(2.0, 0.25, 1.0, rng).hold(0.5);
    add("translation-random", m);
  }
  {
    SyntheticMotion m(fps);
    m.hold(0.5).rotate(Vec3(1, 1, 0), 2.1, 1.5).hold(0.5);
    add("rotation-about-fixed-axis", m);
  }
  {
    // A wrench on a bolt: the hand travels on a 10 cm circle and turns with it.
    SyntheticMotion m(fps);
    m.hold(0.5).turn(Vec3(0.4, 0.1, 1.0), Vec3(0, 0, 1), 1.5, 1.5).hold(0.5);
    add("turn-about-pivot", m);
  }
  {
    // Two translations joined by a corner, with no stop: only the line fit separates them.
    SyntheticMotion m(fps);
    m.hold(0.5).translate(Vec3(0.3, 0, 0), 1.0).translate(Vec3(0, 0.25, 0.1), 1.0).hold(0.5);
    add("corner-without-stop", m);
  }
  return out;
}

// Templates m1, m2, m3 of 3.3.3 under `noise`: a 3 s hold, a rotation about one axis back and forth
// (like turning a screwdriver), a translation along one line back and forth (like sawing).
struct Templates {
  Clip stationary, rotation, translation;
};

inline Templates thesis_templates(double fps, const TrackerNoise& noise, Rng& rng) {
  SyntheticMotion st(fps);
  st.hold(3.0);
  SyntheticMotion ro(fps);
  ro.rotate(Vec3(0.2, 0.3, 1), 1.5, 1.5).rotate(Vec3(0.2, 0.3, 1), -1.5, 1.5);
  SyntheticMotion tr(fps);
  tr.translate(Vec3(0.3, 0.1, 0), 1.0).translate(Vec3(-0.3, -0.1, 0), 1.0);
  Templates t;
  t.stationary = st.observed(noise, rng);
  t.rotation = ro.observed(noise, rng);
  t.translation = tr.observed(noise, rng);
  return t;
}

}  // namespace agp::test
