#include "agp/collision/sphere_cover.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "agp/core/error.hpp"

namespace agp {

namespace {

// max over the quarter circle (u >= 0, |v|) of u A + |v| B, the core of the support-function
// excess formula (docs/collision.md).
double quarter_max(double A, double B) {
  if (A > 0.0 && B > 0.0) return std::hypot(A, B);
  return std::max(A, B);
}

void demand_positive(double x, const char* what) {
  AGP_DEMAND(std::isfinite(x) && x > 0.0,
             "sphere cover: " << what << " must be positive and finite, got " << x);
}

}  // namespace

double ball_excess(const Geometry& g, const Vec3& c, double R) {
  double m = 0.0;  // max over unit n of (n.c - h_P(n))
  switch (g.type) {
    case GeometryType::kSphere:
      m = c.norm() - g.radius;
      break;
    case GeometryType::kBox: {
      const Vec3 D = c.cwiseAbs() - 0.5 * g.size;
      if ((D.array() > 0.0).any()) {
        m = D.cwiseMax(0.0).norm();
      } else {
        m = D.maxCoeff();
      }
      break;
    }
    case GeometryType::kCylinder:
      m = quarter_max(std::hypot(c.x(), c.y()) - g.radius, std::abs(c.z()) - 0.5 * g.length);
      break;
    case GeometryType::kCapsule:
      m = quarter_max(std::hypot(c.x(), c.y()), std::abs(c.z()) - 0.5 * g.length) - g.radius;
      break;
  }
  return std::max(0.0, R + m);
}

namespace {

// One axis of a box grid: m cells, the two end cells of half-size a, the m - 2 inner ones of
// half-size b = (H - 2a) / (m - 2). Smaller end cells let the corner and edge balls (the ones
// that protrude in several directions) shrink while the inner cells stay large.
struct AxisSplit {
  int m = 1;
  double a = 0.0;  // end cell half-size
  double b = 0.0;  // inner cell half-size
};

std::vector<AxisSplit> axis_splits(double H, int max_cells) {
  std::vector<AxisSplit> out;
  out.push_back({1, H, H});
  out.push_back({2, 0.5 * H, 0.5 * H});
  for (int m = 3; m <= max_cells; ++m) {
    for (double f : {0.5, 0.6, 0.7, 0.8, 0.9, 1.0}) {
      const double a = f * H / m;
      out.push_back({m, a, (H - 2.0 * a) / (m - 2)});
    }
  }
  return out;
}

// Cell centres along one axis of half-extent H.
std::vector<double> axis_centres(double H, const AxisSplit& s) {
  std::vector<double> c;
  if (s.m == 1) return {0.0};
  c.push_back(-H + s.a);
  for (int i = 0; i < s.m - 2; ++i) c.push_back(-H + 2.0 * s.a + s.b * (2 * i + 1));
  c.push_back(H - s.a);
  return c;
}

// Largest excess over the cells of a split: the ball of cell (h, D) with half sizes h and
// D_i = |c_i| - H_i <= 0 has excess R + max_i D_i (the support-function formula); per axis the
// worst cells are the end cell (D = -a) and the inner cell next to it (D = -(2a + b)).
double split_excess(const AxisSplit* s) {
  double worst = 0.0;
  for (int mask = 0; mask < 8; ++mask) {
    double h[3], D[3];
    bool exists = true;
    for (int i = 0; i < 3; ++i) {
      const bool inner = (mask >> i) & 1;
      if (inner && s[i].m < 3) exists = false;
      h[i] = inner ? s[i].b : s[i].a;
      D[i] = inner ? -(2.0 * s[i].a + s[i].b) : -s[i].a;
    }
    if (!exists) continue;
    const double R = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    worst = std::max(worst, R + std::max({D[0], D[1], D[2]}));
  }
  return worst;
}

}  // namespace

std::vector<Sphere> cover_box(const Vec3& size, double e) {
  demand_positive(size.x(), "box size x");
  demand_positive(size.y(), "box size y");
  demand_positive(size.z(), "box size z");
  demand_positive(e, "max_sphere_excess");
  const Vec3 H = 0.5 * size;
  std::vector<AxisSplit> splits[3];
  for (int i = 0; i < 3; ++i) splits[i] = axis_splits(H[i], 64);
  // Fewest cells nx * ny * nz whose worst ball excess is at most e (brute force over the axis
  // splits, pruned by the best count; ties go to the smaller excess).
  long best = kMaxCoverSpheres + 1;
  double best_excess = std::numeric_limits<double>::infinity();
  AxisSplit chosen[3];
  for (const AxisSplit& sx : splits[0]) {
    if (sx.m > best) break;
    for (const AxisSplit& sy : splits[1]) {
      if (static_cast<long>(sx.m) * sy.m > best) break;
      for (const AxisSplit& sz : splits[2]) {
        const long count = static_cast<long>(sx.m) * sy.m * sz.m;
        if (count > best) break;
        const AxisSplit s3[3] = {sx, sy, sz};
        const double excess = split_excess(s3);
        if (excess > e) continue;
        if (count < best || excess < best_excess) {
          best = count;
          best_excess = excess;
          chosen[0] = sx;
          chosen[1] = sy;
          chosen[2] = sz;
        }
      }
    }
  }
  AGP_DEMAND(best <= kMaxCoverSpheres, "sphere cover: box "
                                           << size.transpose() << " needs more than "
                                           << kMaxCoverSpheres << " spheres at max_sphere_excess "
                                           << e << " m; raise max_sphere_excess");
  std::vector<double> centres[3], halves[3];
  for (int i = 0; i < 3; ++i) {
    centres[i] = axis_centres(H[i], chosen[i]);
    for (std::size_t k = 0; k < centres[i].size(); ++k) {
      const bool end = k == 0 || k + 1 == centres[i].size();
      halves[i].push_back(chosen[i].m == 1 ? H[i] : (end ? chosen[i].a : chosen[i].b));
    }
  }
  std::vector<Sphere> out;
  out.reserve(static_cast<std::size_t>(best));
  for (std::size_t i = 0; i < centres[0].size(); ++i)
    for (std::size_t j = 0; j < centres[1].size(); ++j)
      for (std::size_t k = 0; k < centres[2].size(); ++k)
        out.push_back({Vec3(centres[0][i], centres[1][j], centres[2][k]),
                       Vec3(halves[0][i], halves[1][j], halves[2][k]).norm()});
  return out;
}

namespace {

int ring_sectors(int i, double multiplier) {
  return std::max(3, static_cast<int>(std::ceil(multiplier * 2.0 * std::numbers::pi * (i + 0.5))));
}

// Centre radius and planar squared radius of the ball around the annular sector
// [rho0, rho1] x [-alpha, alpha]: the farthest points are its corners (docs/collision.md), so
// rho_c is picked among the candidates minimising the larger corner distance.
void sector_ball(double rho0, double rho1, double alpha, double& rho_c, double& planar2) {
  const double ca = std::cos(alpha);
  auto f = [&](double rho, double rc) { return rho * rho + rc * rc - 2.0 * rho * rc * ca; };
  const double candidates[3] = {std::max(0.0, (rho0 + rho1) / (2.0 * ca)), std::max(0.0, rho1 * ca),
                                std::max(0.0, rho0 * ca)};
  planar2 = std::numeric_limits<double>::infinity();
  rho_c = candidates[0];
  for (double rc : candidates) {
    const double v = std::max(f(rho0, rc), f(rho1, rc));
    if (v < planar2) {
      planar2 = v;
      rho_c = rc;
    }
  }
}

// A disk pattern: n_r radial bands (a central disk of radius w = r / n_r and rings of width w,
// ring i cut into ring_sectors(i, multiplier) sectors). n_r = 1 is a single ball on the axis.
struct DiskPattern {
  int n_r = 1;
  double multiplier = 1.0;
  long cells() const {
    long c = 1;
    for (int i = 1; i < n_r; ++i) c += ring_sectors(i, multiplier);
    return c;
  }
};

// Largest excess of the balls of one slab [zc - hz, zc + hz] cut by the pattern.
double slab_excess(const Geometry& g, const DiskPattern& p, double zc, double hz) {
  const double w = g.radius / p.n_r;
  double excess = ball_excess(g, Vec3(0.0, 0.0, zc), std::hypot(w, hz));
  for (int i = 1; i < p.n_r; ++i) {
    double rho_c = 0.0, planar2 = 0.0;
    sector_ball(i * w, (i + 1) * w, std::numbers::pi / ring_sectors(i, p.multiplier), rho_c,
                planar2);
    excess = std::max(excess, ball_excess(g, Vec3(rho_c, 0.0, zc), std::sqrt(planar2 + hz * hz)));
  }
  return excess;
}

void emit_slab(const Geometry& g, const DiskPattern& p, double zc, double hz,
               std::vector<Sphere>& out) {
  const double w = g.radius / p.n_r;
  out.push_back({Vec3(0.0, 0.0, zc), std::hypot(w, hz)});
  for (int i = 1; i < p.n_r; ++i) {
    const int k = ring_sectors(i, p.multiplier);
    double rho_c = 0.0, planar2 = 0.0;
    sector_ball(i * w, (i + 1) * w, std::numbers::pi / k, rho_c, planar2);
    const double R = std::sqrt(planar2 + hz * hz);
    for (int sct = 0; sct < k; ++sct) {
      // Rings alternate their sector phase so that sector seams do not line up radially.
      const double theta = 2.0 * std::numbers::pi * (sct + 0.5 * (i % 2)) / k;
      out.push_back({Vec3(rho_c * std::cos(theta), rho_c * std::sin(theta), zc), R});
    }
  }
}

// A cylinder design: at each end, n_end slabs of half-height hz_end cut by `ends`; in between,
// n_mid slabs of half-height hz_mid cut by `mid` (n_mid may be 0).
struct CylinderDesign {
  DiskPattern ends, mid;
  int n_end = 0;
  double hz_end = 0.0;
  int n_mid = 0;
  double hz_mid = 0.0;
  long count = 0;
  double excess = 0.0;
};

}  // namespace

std::vector<Sphere> cover_cylinder(double r, double length, double e) {
  demand_positive(r, "cylinder radius");
  demand_positive(length, "cylinder length");
  demand_positive(e, "max_sphere_excess");
  Geometry g;
  g.type = GeometryType::kCylinder;
  g.radius = r;
  g.length = length;
  const double h = 0.5 * length;
  const double multipliers[] = {0.5, 0.75, 1.0, 1.25, 1.5, 2.0};
  std::vector<DiskPattern> patterns;
  for (int n_r = 1; n_r <= 64; ++n_r)
    for (double mult : multipliers)
      if (n_r > 1 || mult == 1.0) patterns.push_back({n_r, mult});
  CylinderDesign best;
  best.count = kMaxCoverSpheres + 1;
  auto consider = [&](const CylinderDesign& d) {
    if (d.count < best.count || (d.count == best.count && d.excess < best.excess)) best = d;
  };
  // (1) Uniform slabs, all cut by the same pattern: the end slab has the largest excess.
  for (const DiskPattern& p : patterns) {
    const long cells = p.cells();
    for (int n_z = 1; static_cast<long>(n_z) * cells <= best.count; ++n_z) {
      const double hz = h / n_z;
      const double excess = slab_excess(g, p, h - hz, hz);
      // Stored as n_end = n_z slabs and no middle part (see the emission below).
      if (excess <= e) consider({p, p, n_z, hz, 0, 0.0, n_z * cells, excess});
    }
  }
  // (2) Thin end slabs cut finely (a ball covering a whole end disk of radius r >~ 2.4 e would
  // protrude beyond the cap by more than e) and single axis balls in the middle, as long as they
  // protrude at most e radially: hz_mid <= sqrt((r + e)^2 - r^2).
  const double hz_mid_max = std::sqrt((r + e) * (r + e) - r * r);
  const DiskPattern axis{1, 1.0};
  for (const DiskPattern& p : patterns) {
    const long cells = p.cells();
    for (int n_end = 1; n_end <= 3; ++n_end) {
      if (2L * n_end * cells >= best.count) break;
      for (int k = 1; k <= 32; ++k) {
        const double hz_end = k * e / 8.0;
        const double T = 2.0 * n_end * hz_end;  // thickness of one end region
        if (T >= h) break;
        const double L_mid = length - 2.0 * T;
        const int n_mid = static_cast<int>(std::ceil(L_mid / (2.0 * hz_mid_max)));
        const double hz_mid = L_mid / (2.0 * n_mid);
        const long count = 2L * n_end * cells + n_mid;
        if (count > best.count) continue;
        const double end_excess = slab_excess(g, p, h - hz_end, hz_end);
        const double mid_excess = slab_excess(g, axis, h - T - hz_mid, hz_mid);
        const double excess = std::max(end_excess, mid_excess);
        if (excess <= e) consider({p, axis, n_end, hz_end, n_mid, hz_mid, count, excess});
      }
    }
  }
  AGP_DEMAND(best.count <= kMaxCoverSpheres,
             "sphere cover: cylinder radius "
                 << r << " length " << length << " needs more than " << kMaxCoverSpheres
                 << " spheres at max_sphere_excess " << e << " m; raise max_sphere_excess");
  std::vector<Sphere> out;
  out.reserve(static_cast<std::size_t>(best.count));
  if (best.n_mid == 0) {
    for (int j = 0; j < best.n_end; ++j)
      emit_slab(g, best.ends, -h + best.hz_end * (2 * j + 1), best.hz_end, out);
  } else {
    const double T = 2.0 * best.n_end * best.hz_end;
    for (int j = 0; j < best.n_end; ++j) {
      emit_slab(g, best.ends, -h + best.hz_end * (2 * j + 1), best.hz_end, out);
      emit_slab(g, best.ends, h - best.hz_end * (2 * j + 1), best.hz_end, out);
    }
    for (int j = 0; j < best.n_mid; ++j)
      emit_slab(g, best.mid, -h + T + best.hz_mid * (2 * j + 1), best.hz_mid, out);
  }
  return out;
}

std::vector<Sphere> cover_capsule(double r, double length, double e) {
  demand_positive(r, "capsule radius");
  AGP_DEMAND(std::isfinite(length) && length >= 0.0,
             "sphere cover: capsule length must be non-negative and finite, got " << length);
  demand_positive(e, "max_sphere_excess");
  const double h = 0.5 * length;
  std::vector<Sphere> out;
  out.push_back({Vec3(0.0, 0.0, -h), r});
  if (length == 0.0) return out;
  out.push_back({Vec3(0.0, 0.0, h), r});
  // Balls on the axis cover slabs of half-height hz: radius sqrt(r^2 + hz^2) <= r + e.
  const double hz_max = std::sqrt((r + e) * (r + e) - r * r);
  const int n_z = std::max(1, static_cast<int>(std::ceil(h / hz_max)));
  AGP_DEMAND(n_z + 2 <= kMaxCoverSpheres,
             "sphere cover: capsule radius " << r << " length " << length << " needs more than "
                                             << kMaxCoverSpheres << " spheres at max_sphere_excess "
                                             << e << " m; raise max_sphere_excess");
  const double hz = h / n_z;
  for (int j = 0; j < n_z; ++j)
    out.push_back({Vec3(0.0, 0.0, -h + hz * (2 * j + 1)), std::hypot(r, hz)});
  return out;
}

std::vector<Sphere> sphere_cover(const Geometry& g, double max_excess) {
  std::vector<Sphere> local;
  switch (g.type) {
    case GeometryType::kSphere:
      demand_positive(g.radius, "sphere radius");
      local.push_back({Vec3::Zero(), g.radius});
      break;
    case GeometryType::kBox:
      local = cover_box(g.size, max_excess);
      break;
    case GeometryType::kCylinder:
      local = cover_cylinder(g.radius, g.length, max_excess);
      break;
    case GeometryType::kCapsule:
      local = cover_capsule(g.radius, g.length, max_excess);
      break;
  }
  for (Sphere& s : local) s.center = g.X_LG * s.center;
  return local;
}

}  // namespace agp
