// Tests for the LCP vocabulary (lcp.hpp) and Lemke's method (lemke.hpp). Reference values come from hand derivations,
// brute-force enumeration of complementary bases, and the structure of the generated problems.

#include <doctest/doctest.h>

#include "allocation_counter.hpp"
#include "partrace/contact/lcp.hpp"
#include "partrace/contact/lemke.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

namespace test_lcp {

namespace {

using partrace::contact::complementarity_residual;
using partrace::contact::LcpResult;
using partrace::contact::LcpStatus;
using partrace::contact::LemkeOptions;
using partrace::contact::LemkeSolver;

/// Uniform numbers built from the raw 64-bit output of std::mt19937_64, whose sequence the
/// standard fixes, so every platform generates the same problems (std::uniform_real_distribution
/// is implementation-defined).
class UniformDraw {
 public:
  explicit UniformDraw(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [low, high).
  double operator()(double low, double high) {
    const double unit = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    return low + (high - low) * unit;
  }

 private:
  std::mt19937_64 engine_;
};

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, UniformDraw& draw) {
  Eigen::MatrixXd matrix(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      matrix(i, j) = draw(-1.0, 1.0);
    }
  }
  return matrix;
}

Eigen::VectorXd random_vector(Eigen::Index size, UniformDraw& draw, double low, double high) {
  Eigen::VectorXd vector(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    vector(i) = draw(low, high);
  }
  return vector;
}

/// M = A A^T + shift I with A (n x n) uniform in [-1, 1]: symmetric positive definite.
Eigen::MatrixXd random_positive_definite(Eigen::Index n, double shift, UniformDraw& draw) {
  const Eigen::MatrixXd A = random_matrix(n, n, draw);
  return A * A.transpose() + shift * Eigen::MatrixXd::Identity(n, n);
}

/// Solution of a small LCP with positive definite M (unique), found by trying every set of
/// indices that may be positive and solving the corresponding principal system directly.
Eigen::VectorXd solve_by_enumeration(const Eigen::MatrixXd& M, const Eigen::VectorXd& q) {
  const Eigen::Index n = q.size();
  for (std::uint32_t support = 0; support < (1u << n); ++support) {
    Eigen::VectorXi indices(n);
    Eigen::Index count = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (support & (1u << i)) {
        indices(count++) = static_cast<int>(i);
      }
    }
    Eigen::MatrixXd principal(count, count);
    Eigen::VectorXd rhs(count);
    for (Eigen::Index a = 0; a < count; ++a) {
      rhs(a) = -q(indices(a));
      for (Eigen::Index b = 0; b < count; ++b) {
        principal(a, b) = M(indices(a), indices(b));
      }
    }
    const Eigen::VectorXd z_support = principal.partialPivLu().solve(rhs);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    for (Eigen::Index a = 0; a < count; ++a) {
      z(indices(a)) = z_support(a);
    }
    const Eigen::VectorXd w = M * z + q;
    if (z.minCoeff() >= -1e-12 && w.minCoeff() >= -1e-12) {
      return z;
    }
  }
  FAIL("enumeration found no complementary solution");
  return {};
}

LcpResult solve_with_lemke(const Eigen::MatrixXd& M, const Eigen::VectorXd& q,
                           Eigen::VectorXd& z) {
  LemkeSolver solver(static_cast<int>(q.size()));
  z.resize(q.size());
  return solver.solve(M, q, z);
}

/// Message of the std::invalid_argument thrown by `action`, or "" if none was thrown.
template <typename Action>
std::string invalid_argument_message(Action&& action) {
  try {
    action();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST_SUITE("contact/lcp") {
  TEST_CASE("to_string names every status") {
    CHECK(partrace::contact::to_string(LcpStatus::solved) == "solved");
    CHECK(partrace::contact::to_string(LcpStatus::max_iterations) == "max_iterations");
    CHECK(partrace::contact::to_string(LcpStatus::ray_termination) == "ray_termination");
    CHECK(partrace::contact::to_string(LcpStatus::invalid_input) == "invalid_input");
    CHECK(partrace::contact::to_string(LcpStatus::too_large) == "too_large");
  }

  TEST_CASE("complementarity_residual is the infinity norm of min(z, w)") {
    const Eigen::Matrix2d M = Eigen::Matrix2d::Identity();
    const Eigen::Vector2d q(1.0, -2.0);
    // w = (1, 1): row 0 complementary, row 1 has z = 3 against w = 1.
    CHECK(complementarity_residual(M, q, Eigen::Vector2d(0.0, 3.0)) == doctest::Approx(1.0));
    // w = (0.5, 0): the negative z_0 = -0.5 is the violation.
    CHECK(complementarity_residual(M, q, Eigen::Vector2d(-0.5, 2.0)) == doctest::Approx(0.5));
    // z = 0 gives w = q, whose negative entry -2 is the violation.
    CHECK(complementarity_residual(M, q, Eigen::Vector2d::Zero()) == doctest::Approx(2.0));
    // The exact solution z = (0, 2), w = (1, 0).
    CHECK(complementarity_residual(M, q, Eigen::Vector2d(0.0, 2.0)) == 0.0);
    CHECK(std::isnan(complementarity_residual(
        M, q, Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0))));
    CHECK(invalid_argument_message([&] {
            (void)complementarity_residual(M, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero());
          }) == "complementarity_residual: q has size 3, M is 2 x 2");
  }

  TEST_CASE("Lemke solves hand-derived 2 x 2 problems") {
    const Eigen::Matrix2d M{{2.0, 1.0}, {1.0, 2.0}};
    Eigen::VectorXd z;

    SUBCASE("both unknowns active: z = M^-1 (-q) = (4/3, 7/3)") {
      const LcpResult result = solve_with_lemke(M, Eigen::Vector2d(-5.0, -6.0), z);
      CHECK(result.status == LcpStatus::solved);
      CHECK(z(0) == doctest::Approx(4.0 / 3.0).epsilon(1e-14));
      CHECK(z(1) == doctest::Approx(7.0 / 3.0).epsilon(1e-14));
      CHECK(result.residual < 1e-14);
    }
    SUBCASE("one unknown active: z = (1/2, 0), w = (0, 9/2)") {
      const Eigen::Vector2d q(-1.0, 4.0);
      const LcpResult result = solve_with_lemke(M, q, z);
      CHECK(result.status == LcpStatus::solved);
      CHECK(z(0) == doctest::Approx(0.5).epsilon(1e-14));
      CHECK(z(1) == 0.0);
      CHECK((M * z + q)(1) == doctest::Approx(4.5).epsilon(1e-14));
    }
    SUBCASE("q >= 0 returns z = 0 without pivoting") {
      z = Eigen::Vector2d(7.0, -3.0);
      LemkeSolver solver(2);
      const LcpResult result = solver.solve(M, Eigen::Vector2d(0.0, 3.0), z);
      CHECK(result.status == LcpStatus::solved);
      CHECK(result.iterations == 0);
      CHECK(result.residual == 0.0);
      CHECK(z.isZero(0.0));
    }
  }

  TEST_CASE("Lemke matches enumeration of complementary bases on small positive definite LCPs") {
    for (int n = 1; n <= 7; ++n) {
      for (std::uint64_t seed = 0; seed < 6; ++seed) {
        CAPTURE(n);
        CAPTURE(seed);
        UniformDraw draw(1000 * static_cast<std::uint64_t>(n) + seed);
        const Eigen::MatrixXd M = random_positive_definite(n, 0.1, draw);
        const Eigen::VectorXd q = random_vector(n, draw, -1.0, 1.0);
        Eigen::VectorXd z;
        const LcpResult result = solve_with_lemke(M, q, z);
        REQUIRE(result.status == LcpStatus::solved);
        CHECK((z - solve_by_enumeration(M, q)).lpNorm<Eigen::Infinity>() < 1e-9);
      }
    }
  }

  TEST_CASE("Lemke solves random positive definite LCPs to residual 1e-10") {
    LemkeSolver solver(60);
    for (const int n : {5, 10, 20, 35, 50, 60}) {
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        CAPTURE(n);
        CAPTURE(seed);
        UniformDraw draw(7919 * seed + static_cast<std::uint64_t>(n));
        const Eigen::MatrixXd M = random_positive_definite(n, 0.01, draw);
        const Eigen::VectorXd q = random_vector(n, draw, -1.0, 1.0);
        Eigen::VectorXd z(n);
        const LcpResult result = solver.solve(M, q, z);
        REQUIRE(result.status == LcpStatus::solved);
        CHECK(result.residual < 1e-10);
        CHECK(result.residual == complementarity_residual(M, q, z));
        CHECK(result.iterations <= solver.max_pivots(n));
        CHECK(z.minCoeff() >= 0.0);
      }
    }
  }

  TEST_CASE("Lemke solves feasible positive semi-definite LCPs and recovers w") {
    // M = A A^T (rank r < n), q = w0 - M x0 with x0, w0 >= 0 complementary, so (x0, w0) solves
    // the LCP. The LCP is the optimality condition of min 1/2 z^T M z + q^T z over z >= 0, and
    // all minimisers of a convex quadratic share M z, so every solution has w = w0.
    LemkeSolver solver(60);
    for (const int n : {6, 15, 30, 60}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(n);
        CAPTURE(seed);
        UniformDraw draw(104729 * seed + static_cast<std::uint64_t>(n));
        const Eigen::Index rank = n / 2;
        const Eigen::MatrixXd A = random_matrix(n, rank, draw);
        const Eigen::MatrixXd M = A * A.transpose();
        Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
        Eigen::VectorXd w0 = Eigen::VectorXd::Zero(n);
        for (Eigen::Index i = 0; i < n; ++i) {
          if (draw(0.0, 1.0) < 0.5) {
            x0(i) = draw(0.1, 1.0);
          } else {
            w0(i) = draw(0.0, 1.0);
          }
        }
        const Eigen::VectorXd q = w0 - M * x0;
        Eigen::VectorXd z(n);
        const LcpResult result = solver.solve(M, q, z);
        REQUIRE(result.status == LcpStatus::solved);
        CHECK(result.residual < 1e-10);
        CHECK((M * z + q - w0).lpNorm<Eigen::Infinity>() < 1e-8);
      }
    }
  }

  TEST_CASE("Lemke is scale-invariant: positive definite LCPs scaled by 1e-13 .. 1e12 solve to the scaled answer") {
    // LCP(a M, b q) is solved by (b / a) z when z solves LCP(M, q); equilibration makes every
    // pivot and tie decision the same, so the answer matches to rounding and the relative
    // residual stays at rounding level (before equilibration, 1e12 and 1e-11 gave residuals up to
    // 8 % and 1e-13 ended in ray termination).
    LemkeSolver solver(40);
    for (const int n : {4, 12, 40}) {
      UniformDraw draw(4242 + static_cast<std::uint64_t>(n));
      const Eigen::MatrixXd M = random_positive_definite(n, 0.01, draw);
      const Eigen::VectorXd q = random_vector(n, draw, -1.0, 1.0);
      Eigen::VectorXd reference(n);
      REQUIRE(solver.solve(M, q, reference).status == LcpStatus::solved);
      for (const double matrix_scale : {1e-13, 1e-11, 1e-6, 1.0, 1e6, 1e12}) {
        for (const double offset_scale : {1e-12, 1.0, 1e12}) {
          CAPTURE(n);
          CAPTURE(matrix_scale);
          CAPTURE(offset_scale);
          Eigen::VectorXd z(n);
          const LcpResult result = solver.solve(matrix_scale * M, offset_scale * q, z);
          REQUIRE(result.status == LcpStatus::solved);
          CHECK(result.relative_residual < 1e-12);
          const double answer_scale = offset_scale / matrix_scale;
          CHECK((z / answer_scale - reference).lpNorm<Eigen::Infinity>() < 1e-9 * (1.0 + reference.lpNorm<Eigen::Infinity>()));
        }
      }
      // Rows and columns in different units (a diagonal change of variables D): still solved.
      Eigen::VectorXd units(n);
      for (Eigen::Index i = 0; i < n; ++i) units(i) = std::pow(10.0, 6.0 * draw(-1.0, 1.0));
      Eigen::VectorXd z(n);
      const LcpResult result = solver.solve(units.asDiagonal() * M * units.asDiagonal(), units.asDiagonal() * q, z);
      REQUIRE(result.status == LcpStatus::solved);
      CHECK(result.relative_residual < 1e-12);
      CHECK((units.asDiagonal() * z - reference).lpNorm<Eigen::Infinity>() < 1e-8 * (1.0 + reference.lpNorm<Eigen::Infinity>()));
    }
  }

  TEST_CASE("Lemke terminates on degenerate problems") {
    Eigen::VectorXd z;

    SUBCASE("zero and repeated entries in q: z = (1/3, 1/3, 0)") {
      const Eigen::Matrix3d M{{2.0, 1.0, 1.0}, {1.0, 2.0, 1.0}, {1.0, 1.0, 2.0}};
      const Eigen::Vector3d q(-1.0, -1.0, 0.0);
      const LcpResult result = solve_with_lemke(M, q, z);
      REQUIRE(result.status == LcpStatus::solved);
      CHECK((z - Eigen::Vector3d(1.0, 1.0, 0.0) / 3.0).lpNorm<Eigen::Infinity>() < 1e-14);
      CHECK((M * z + q)(2) == doctest::Approx(2.0 / 3.0));
    }
    SUBCASE("all entries of q equal: z_i = 1 / (n + 2) for M = 2 I + 1 1^T") {
      const int n = 6;
      const Eigen::MatrixXd M =
          2.0 * Eigen::MatrixXd::Identity(n, n) + Eigen::MatrixXd::Ones(n, n);
      const LcpResult result = solve_with_lemke(M, -Eigen::VectorXd::Ones(n), z);
      REQUIRE(result.status == LcpStatus::solved);
      CHECK((z - Eigen::VectorXd::Constant(n, 1.0 / (n + 2))).lpNorm<Eigen::Infinity>() <
            1e-14);
    }
    SUBCASE("identical rows and columns: M = 1 1^T, any z >= 0 with sum 1 solves") {
      const int n = 4;
      const Eigen::MatrixXd M = Eigen::MatrixXd::Ones(n, n);
      const Eigen::VectorXd q = -Eigen::VectorXd::Ones(n);
      const LcpResult result = solve_with_lemke(M, q, z);
      REQUIRE(result.status == LcpStatus::solved);
      CHECK(result.residual < 1e-14);
      CHECK(z.sum() == doctest::Approx(1.0));
    }
    SUBCASE("cyclic matrices with all q_i tied (Murty's degenerate example for n = 3)") {
      // M = I + 2 * (cyclic shift), q = -1; z = 1/3 gives w = 0. All q_i tie, so the path is
      // degenerate: breaking ratio ties by lowest row index instead of lexicographically makes
      // Lemke's method cycle here (n = 3) until the pivot budget runs out. M is strictly
      // copositive (non-negative, positive diagonal), so Lemke must succeed. For odd n every proper
      // principal minor is 1 and det M = 1 + 2^n, so M is a P-matrix and z = 1/3 is the only
      // solution; for even n det M = 1 - 2^n < 0 and others exist, e.g. z = (1, 0, 1, 0, ...).
      for (int n = 3; n <= 10; ++n) {
        CAPTURE(n);
        Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
        for (int i = 0; i < n; ++i) {
          M(i, (i + 1) % n) = 2.0;
        }
        const LcpResult result = solve_with_lemke(M, -Eigen::VectorXd::Ones(n), z);
        REQUIRE(result.status == LcpStatus::solved);
        CHECK(result.residual < 1e-14);
        if (n % 2 == 1) {
          CHECK((z - Eigen::VectorXd::Constant(n, 1.0 / 3.0)).lpNorm<Eigen::Infinity>() <
                1e-14);
        }
      }
    }
    SUBCASE("zero row and column: M = diag(0, 1), q = (0, -1) gives z_1 = 1, w_0 = 0") {
      const Eigen::Matrix2d M{{0.0, 0.0}, {0.0, 1.0}};
      const Eigen::Vector2d q(0.0, -1.0);
      const LcpResult result = solve_with_lemke(M, q, z);
      REQUIRE(result.status == LcpStatus::solved);
      CHECK(z(1) == doctest::Approx(1.0));
      CHECK(result.residual < 1e-14);
    }
    SUBCASE("random positive definite M with q made of zeros and repeated values") {
      for (std::uint64_t seed = 0; seed < 10; ++seed) {
        CAPTURE(seed);
        UniformDraw draw(555 + seed);
        const int n = 7;
        const Eigen::MatrixXd M = random_positive_definite(n, 0.1, draw);
        Eigen::VectorXd q(n);
        q << 0.0, -1.0, 0.0, -1.0, -1.0, 0.0, 0.5;
        LemkeSolver solver(n);
        z.resize(n);
        const LcpResult result = solver.solve(M, q, z);
        REQUIRE(result.status == LcpStatus::solved);
        CHECK(result.iterations <= solver.max_pivots(n));
        CHECK((z - solve_by_enumeration(M, q)).lpNorm<Eigen::Infinity>() < 1e-9);
      }
    }
  }

  TEST_CASE("Lemke reports ray termination for infeasible problems") {
    Eigen::VectorXd z;
    SUBCASE("M = -I, q < 0: w = q - z < 0 for every z >= 0") {
      const LcpResult result = solve_with_lemke(-Eigen::Matrix2d::Identity(),
                                                Eigen::Vector2d(-1.0, -2.0), z);
      CHECK(result.status == LcpStatus::ray_termination);
      CHECK(result.residual > 0.5);
    }
    SUBCASE("skew-symmetric M: w_0 = -z_1 - 1 < 0 for every z >= 0") {
      const Eigen::Matrix2d M{{0.0, -1.0}, {1.0, 0.0}};
      CHECK(solve_with_lemke(M, Eigen::Vector2d(-1.0, -1.0), z).status ==
            LcpStatus::ray_termination);
    }
    SUBCASE("M = 0, q < 0") {
      CHECK(solve_with_lemke(Eigen::Matrix3d::Zero(), Eigen::Vector3d(1.0, -1.0, 0.0), z)
                .status == LcpStatus::ray_termination);
    }
  }

  TEST_CASE("Lemke stops at the pivot budget") {
    // Solving this problem takes the initial pivot, then z_0 and z_1 entering, and z0 leaving.
    LemkeOptions options;
    options.max_pivots = 1;
    options.retry_regularization = 0.0;  // the first path alone (the regularised retries get a budget each)
    LemkeSolver solver(2, options);
    CHECK(solver.max_pivots(2) == 1);
    CHECK(LemkeSolver(2).max_pivots(10) == 600);
    Eigen::VectorXd z(2);
    const LcpResult result =
        solver.solve(Eigen::Matrix2d{{2.0, 1.0}, {1.0, 2.0}}, Eigen::Vector2d(-5.0, -6.0), z);
    CHECK(result.status == LcpStatus::max_iterations);
    CHECK(result.iterations == 1);
    CHECK(result.residual > 0.0);
  }

  TEST_CASE("Lemke rejects non-finite input without throwing") {
    LemkeSolver solver(2);
    Eigen::VectorXd z = Eigen::Vector2d(1.0, 1.0);
    Eigen::Matrix2d M = Eigen::Matrix2d::Identity();
    M(0, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK(solver.solve(M, Eigen::Vector2d(-1.0, -1.0), z).status == LcpStatus::invalid_input);
    CHECK(z.isZero(0.0));
    const Eigen::Vector2d q(-1.0, std::numeric_limits<double>::infinity());
    CHECK(solver.solve(Eigen::Matrix2d::Identity(), q, z).status == LcpStatus::invalid_input);
  }

  TEST_CASE("Lemke validates sizes, capacity and options") {
    LemkeSolver solver(4);
    Eigen::VectorXd z4(4);
    const Eigen::MatrixXd M4 = Eigen::MatrixXd::Identity(4, 4);
    CHECK(invalid_argument_message([&] { solver.solve(M4, Eigen::VectorXd::Zero(5), z4); }) ==
          "LemkeSolver::solve: q has size 5, M is 4 x 4");
    Eigen::VectorXd z3(3);
    CHECK(invalid_argument_message([&] { solver.solve(M4, Eigen::VectorXd::Zero(4), z3); }) ==
          "LemkeSolver::solve: z has size 3, M is 4 x 4");
    CHECK(invalid_argument_message([&] {
            solver.solve(Eigen::MatrixXd::Zero(4, 3), Eigen::VectorXd::Zero(4), z4);
          }) == "LemkeSolver::solve: M is 4 x 3, expected a square matrix");
    Eigen::VectorXd z5(5);
    CHECK(invalid_argument_message([&] {
            solver.solve(Eigen::MatrixXd::Identity(5, 5), -Eigen::VectorXd::Ones(5), z5);
          }) == "LemkeSolver::solve: M is 5 x 5, larger than capacity 4");
    CHECK_THROWS_WITH_AS(LemkeSolver(-1), "LemkeSolver: capacity must be >= 0, got -1",
                         std::invalid_argument);
    LemkeOptions bad_pivots;
    bad_pivots.max_pivots = 0;
    CHECK_THROWS_WITH_AS(LemkeSolver(3, bad_pivots), "LemkeOptions::max_pivots must be >= 1, got 0",
                         std::invalid_argument);
    LemkeOptions bad_tolerance;
    bad_tolerance.pivot_tolerance = -1e-9;
    CHECK(invalid_argument_message([&] { LemkeSolver(3, bad_tolerance); }) ==
          "LemkeOptions::pivot_tolerance must be finite and >= 0, got -1e-09");
    LemkeOptions bad_tie;
    bad_tie.tie_tolerance = std::numeric_limits<double>::infinity();
    CHECK(invalid_argument_message([&] { LemkeSolver(3, bad_tie); }).find("tie_tolerance") !=
          std::string::npos);
  }

  TEST_CASE("Lemke handles the empty problem") {
    LemkeSolver solver(0);
    Eigen::VectorXd z(0);
    const LcpResult result = solver.solve(Eigen::MatrixXd(0, 0), Eigen::VectorXd(0), z);
    CHECK(result.status == LcpStatus::solved);
    CHECK(result.residual == 0.0);
  }

  TEST_CASE("Lemke allocates no memory after construction") {
    LemkeSolver lemke(40);
    UniformDraw draw(2024);
    const Eigen::MatrixXd M_large = random_positive_definite(40, 0.01, draw);
    const Eigen::VectorXd q_large = random_vector(40, draw, -1.0, 1.0);
    const Eigen::MatrixXd M_small = random_positive_definite(7, 1.0, draw);
    const Eigen::VectorXd q_small = random_vector(7, draw, -1.0, 1.0);
    const Eigen::Matrix2d M_ray = -Eigen::Matrix2d::Identity();
    const Eigen::Vector2d q_ray(-1.0, -1.0);
    Eigen::VectorXd z_large(40);
    Eigen::VectorXd z_small(7);
    Eigen::VectorXd z_ray(2);

    std::size_t allocation_count = 0;
    LcpResult large, small, ray, block;
    double residual = 0.0;
    {
      const partrace::test::AllocationCounter allocations;
      large = lemke.solve(M_large, q_large, z_large);
      small = lemke.solve(M_small, q_small, z_small);
      ray = lemke.solve(M_ray, q_ray, z_ray);
      block = lemke.solve(M_large.topLeftCorner(7, 7), q_large.head(7), z_large.head(7));
      residual = complementarity_residual(M_small, q_small, z_small);
      allocation_count = allocations.count();
    }

    CHECK(allocation_count == 0);
    CHECK(large.status == LcpStatus::solved);
    CHECK(large.residual < 1e-10);
    CHECK(small.status == LcpStatus::solved);
    CHECK(residual == small.residual);
    CHECK(ray.status == LcpStatus::ray_termination);
    CHECK(block.status == LcpStatus::solved);
  }
}

}  // namespace test_lcp
