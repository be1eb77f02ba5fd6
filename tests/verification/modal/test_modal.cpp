// Requirements: the modal analysis' mass matrices carry exactly the bodies' mass; its frequencies
// match closed-form beam theory in the slender limit (Euler–Bernoulli, Timoshenko, the axial rod),
// a PD bar's axial frequency tends to the continuum value as Δx → 0, and a beam with an embedded PD
// block vibrates like the beam alone. References come from closed forms, not from this code; the
// I-beam against CalculiX is in test_modal_ibeam.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

constexpr double kE = 70000, kNu = 0.3, kRho = 2.7e-9;  // aluminium in mm, N, MPa, t

Results run_text(const std::string& text, const std::vector<Override>& overrides = {}) {
  return test::run_scene_text(test::make_kernel(), text, overrides).results;
}

/// A cantilever of b (x) × h (z) × L with a TE expansion; modes requested.
std::string cantilever(double b, double h, double length, int order, int elements, int modes) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(
materials:
  al: {type: isotropic, youngs_modulus: %g, poisson_ratio: %g, density: %g}
sections:
  s: {type: rectangle, width: %g, height: %g, mesh: {element: L9, divisions: {x: 1, z: 2}}}
bodies:
  beam: {type: cuf_beam, section: s, material: al, expansion: {type: taylor, order: %d},
         axis: {from: 0, to: %g, elements: %d, element: B4}}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
analysis: {type: modal, modes: %d}
probes:
  tip: [0, %g, 0]
)",
                kE, kNu, kRho, b, h, order, length, elements, modes, length);
  return buf;
}

/// Root of f in [lo, hi] by bisection (f changes sign there).
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  double flo = f(lo);
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi), fm = f(mid);
    if ((fm < 0) == (flo < 0)) lo = mid, flo = fm;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

/// The n lowest roots of f on (0, hi], found by scanning for sign changes.
std::vector<double> roots(const std::function<double(double)>& f, double hi, int n) {
  std::vector<double> out;
  const int steps = 200000;
  double prev = f(hi / steps);
  for (int k = 2; k <= steps && static_cast<int>(out.size()) < n; ++k) {
    const double x = hi * k / steps, v = f(x);
    if ((v < 0) != (prev < 0)) out.push_back(bisect(f, hi * (k - 1) / steps, x));
    prev = v;
  }
  return out;
}

/// Euler–Bernoulli cantilever frequencies (Hz): 1 + cos(βL) cosh(βL) = 0, ω = (βL)²/L² sqrt(EI/(ρA)).
std::vector<double> euler_bernoulli(double i, double a, double length, int n) {
  const auto bl = roots([](double x) { return 1 + std::cos(x) * std::cosh(x); }, 4 * n + 2, n);
  std::vector<double> f;
  for (double x : bl) f.push_back(x * x / (length * length) * std::sqrt(kE * i / (kRho * a)) / (2 * std::numbers::pi));
  return f;
}

/// Timoshenko cantilever frequencies (Hz), clamped–free frequency equation (Huang 1961):
/// 2 + [b²(r²−s²)² + 2] cosh(bα) cos(bβ) − b(r²+s²)/sqrt(1 − b²r²s²) · sinh(bα) sin(bβ) = 0 with
/// b² = ρAω²L⁴/(EI), r² = I/(AL²), s² = EI/(κAGL²). κ = 10(1+ν)/(12+11ν) for a rectangle (Cowper).
std::vector<double> timoshenko(double i, double a, double length, int n) {
  const double g = kE / (2 * (1 + kNu)), kappa = 10 * (1 + kNu) / (12 + 11 * kNu);
  const double r2 = i / (a * length * length), s2 = kE * i / (kappa * a * g * length * length);
  auto eq = [&](double omega) {
    const double b2 = kRho * a * omega * omega * std::pow(length, 4) / (kE * i), b = std::sqrt(b2);
    const double root = std::sqrt((r2 - s2) * (r2 - s2) + 4 / b2);
    const double al = std::sqrt(std::max(0.0, -(r2 + s2) + root) / 2), be = std::sqrt((r2 + s2 + root) / 2);
    return 2 + (b2 * (r2 - s2) * (r2 - s2) + 2) * std::cosh(b * al) * std::cos(b * be) -
           b * (r2 + s2) / std::sqrt(1 - b2 * r2 * s2) * std::sinh(b * al) * std::sin(b * be);
  };
  // Scan up to 1.5× the Euler–Bernoulli frequency of mode n (shear only lowers them).
  const double hi = 1.5 * 2 * std::numbers::pi * euler_bernoulli(i, a, length, n).back();
  std::vector<double> f;
  for (double w : roots(eq, hi, n)) f.push_back(w / (2 * std::numbers::pi));
  return f;
}

/// Frequencies of the modes whose tip displacement is mostly along `axis` (0 x, 1 y, 2 z).
std::vector<double> family(const Results& r, int axis) {
  std::vector<double> f;
  for (const auto& m : r.modal->modes) {
    const auto& u = m.probes.at("tip");
    const double big = std::max({std::abs(u[0]), std::abs(u[1]), std::abs(u[2])});
    if (big > 1e-3 && std::abs(u[axis]) == big) f.push_back(m.frequency_hz);
  }
  return f;
}

}  // namespace

// Expected: a unit rigid translation carries ρ × volume through M, exactly (to round-off), for
// Taylor and Lagrange beams (with a span whose web is removed) and for PD particles.
TEST(ModalMass, RigidTranslationGivesTheTotalMass) {
  const Results te = run_text(cantilever(10, 20, 500, 2, 5, 3));
  EXPECT_NEAR(te.modal->total_mass, kRho * 10 * 20 * 500, 1e-12 * kRho * 1e5);
  const char* le = R"(
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2, density: 2.7e-9}
sections:
  ibeam: {type: i_section, flange_width: 41, flange_thickness: 3, web_thickness: 3, height: 47,
          mesh: {element: L9, divisions: {flange: [2, 1, 2], flange_thickness: 1, web: 4}}}
bodies:
  beam: {type: cuf_beam, section: ibeam, material: al, expansion: {type: lagrange},
         axis: {from: 0, to: 1000, elements: 10, element: B4}, remove: [{parts: [web], from: 400, to: 600}]}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
analysis: {type: modal, modes: 3}
)";
  const Results l = run_text(le);
  // 369 mm² over the span, less the web (3 × 41 mm²) over 200 mm.
  EXPECT_NEAR(l.modal->total_mass, 2.7e-9 * (369 * 1000 - 123 * 200), 1e-12 * 2.7e-9 * 369e3);
  const char* pd = R"(
materials:
  m: {type: isotropic, youngs_modulus: 70000, poisson_ratio: 0.25, density: 2.7e-9}
bodies:
  b: {type: osb_pd, material: m, spacing: 1, horizon: 2, region: {type: box, min: [0, 0, 0], max: [4, 8, 4]}}
constraints:
  - {type: clamp, body: b, at: {y: [0, 1]}}
analysis: {type: modal, modes: 3}
)";
  const Results p = run_text(pd);
  EXPECT_NEAR(p.modal->total_mass, 2.7e-9 * 128, 1e-12 * 2.7e-9 * 128);
  // The clamped layer (16 particles) does not move: the movable mass excludes it.
  EXPECT_NEAR(p.modal->movable_mass[1], 2.7e-9 * (128 - 16), 1e-12 * 2.7e-9 * 128);
}

// Expected: a slender cantilever (10 × 20 mm, TE-3, B4 elements of 12.5 mm) has the Timoshenko
// frequencies of its first three bending modes in each plane, Euler–Bernoulli's and the axial rod's
// sqrt(E/ρ)/(4L), within 0.5 % at L/h = 50; what is left is the 3D model's own physics — a clamp that
// also stops the section's Poisson contraction stiffens a boundary layer about h long (with ν = 0 the
// same model is within 1e-4 of Euler–Bernoulli) — so every difference to beam theory at least nearly
// halves when the beam is twice as long (the slender limit: it shrinks like h/L).
TEST(ModalBeam, SlenderCantileverMatchesBeamTheory) {
  const double b = 10, h = 20, a = b * h;
  const double ix = h * b * b * b / 12, iz = b * h * h * h / 12;  // bending along x bends about z: h b³/12
  std::vector<double> worst;
  for (const double length : {1000.0, 2000.0}) {
    const Results r = run_text(cantilever(b, h, length, 3, static_cast<int>(length / 12.5), 16));
    ASSERT_TRUE(r.modal);
    const auto fx = family(r, 0), fz = family(r, 2), fy = family(r, 1);
    ASSERT_GE(fx.size(), 3u);
    ASSERT_GE(fz.size(), 3u);
    const auto tx = timoshenko(ix, a, length, 3), tz = timoshenko(iz, a, length, 3);
    const auto ex = euler_bernoulli(ix, a, length, 3), ez = euler_bernoulli(iz, a, length, 3);
    double d = 0;
    for (int n = 0; n < 3; ++n) {
      std::printf(
          "[ modal ] L/h = %g, bending %d: x %.5f Hz (Timoshenko %.5f, EB %.5f), z %.5f Hz (Timoshenko %.5f, EB %.5f)\n",
          length / h, n + 1, fx[n], tx[n], ex[n], fz[n], tz[n], ez[n]);
      for (double ratio : {fx[n] / tx[n], fz[n] / tz[n], fx[n] / ex[n], fz[n] / ez[n]}) {
        EXPECT_NEAR(ratio, 1.0, 5e-3) << "L/h = " << length / h << ", mode " << n + 1;
        d = std::max(d, std::abs(ratio - 1));
      }
    }
    worst.push_back(d);
    if (length > 1000) continue;  // the longer beam's axial mode lies above its first 16 modes
    ASSERT_GE(fy.size(), 1u);
    const double rod = std::sqrt(kE / kRho) / (4 * length);
    std::printf("[ modal ] L/h = %g, axial 1: %.4f Hz (rod %.4f)\n", length / h, fy[0], rod);
    EXPECT_NEAR(fy[0] / rod, 1.0, 5e-3);
  }
  std::printf("[ modal ] largest bending difference to beam theory: %.3e at L/h = 50, %.3e at L/h = 100\n", worst[0],
              worst[1]);
  EXPECT_LT(worst[1], 0.6 * worst[0]);
}

// Expected: a PD bar's first axial frequency tends to the continuum rod's sqrt(E/ρ)/(4L) as the
// spacing shrinks at fixed δ/Δx (affine surface correction), the error decreasing at every step.
TEST(ModalPd, BarAxialFrequencyConvergesToTheContinuum) {
  std::vector<double> err;
  const double length = 40;
  for (double dx : {2.0, 1.0, 0.5}) {
    char buf[1024];
    std::snprintf(buf, sizeof buf, R"(
materials:
  m: {type: isotropic, youngs_modulus: 70000, poisson_ratio: 0.25, density: 2.7e-9}
bodies:
  bar: {type: osb_pd, material: m, spacing: %g, horizon_factor: 2, surface_correction: affine,
        region: {type: box, min: [0, %g, 0], max: [4, 40, 4]}}
constraints:
  - {type: clamp, body: bar, at: {y: [%g, 0]}}
analysis: {type: modal, modes: 8}
probes:
  tip: {at: [2, %g, 2], body: bar}
)",
                  dx, -dx, -dx, length - dx / 2);
    const Results r = run_text(buf);
    // The clamped layer sits just below y = 0, so the free length is 40 mm at every spacing.
    double f = 0;
    for (const auto& m : r.modal->modes)
      if (m.effective_mass_fraction[1] > 0.5) {
        f = m.frequency_hz;
        break;
      }
    ASSERT_GT(f, 0) << "no axial mode among the first 8 at Δx = " << dx;
    const double rod = std::sqrt(70000 / 2.7e-9) / (4 * length);
    err.push_back(std::abs(f / rod - 1));
    std::printf("[ modal ] PD bar Δx = %g: axial %.1f Hz, rod %.1f Hz, error %.2f %%\n", dx, f, rod, 100 * err.back());
  }
  for (std::size_t k = 1; k < err.size(); ++k) EXPECT_LT(err[k], err[k - 1]) << "step " << k;
  EXPECT_LT(err.back(), 0.02);
}

// Expected: the 4 × 4 × 100 mm bar of the coupling verification (PD block over 40 ≤ y ≤ 60, Δx =
// 0.5, δ = 2Δx, affine) has the FE-only bar's first six frequencies within 1 %.
TEST(ModalCoupled, BeamWithAPdBlockVibratesLikeTheBeam) {
  const char* fe = R"(
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2, density: 2.7e-9}
sections:
  sq: {type: rectangle, width: 4, height: 4, mesh: {element: L9, divisions: {x: 2, z: 2}}}
bodies:
  beam: {type: cuf_beam, section: sq, material: al, expansion: {type: taylor, order: 2},
         axis: {from: 0, to: 100, elements: 10, element: B4}}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
analysis: {type: modal, modes: 6}
)";
  std::string coupled = fe;
  const std::string axis = "axis: {from: 0, to: 100, elements: 10, element: B4}}";
  coupled.replace(coupled.find(axis), axis.size(),
                  "axis: {from: 0, to: 100, elements: 10, element: B4},\n"
                  "         remove: [{parts: [section], from: 40, to: 60}]}\n"
                  "  block: {type: osb_pd, material: al, spacing: 0.5, horizon_factor: 2, partial_volumes: true,\n"
                  "          surface_correction: affine, region: {type: box, min: [-2, 39.75, -2], max: [2, 60.25, 2]}}\n"
                  "couplings:\n  - {type: lagrange_multiplier, bodies: [beam, block]}");
  const Results a = run_text(fe), b = run_text(coupled);
  ASSERT_EQ(a.modal->modes.size(), 6u);
  ASSERT_EQ(b.modal->modes.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    const double fa = a.modal->modes[k].frequency_hz, fb = b.modal->modes[k].frequency_hz;
    std::printf("[ modal ] mode %zu: FE-only %.2f Hz, coupled %.2f Hz (%+.3f %%)\n", k + 1, fa, fb, 100 * (fb / fa - 1));
    EXPECT_NEAR(fb / fa, 1.0, 0.01) << "mode " << k + 1;
  }
}
