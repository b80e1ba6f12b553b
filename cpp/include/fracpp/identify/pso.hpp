#pragma once
/// \file
/// Particle swarm minimisation with Lévy-flight randomisation of the velocity update
/// (dissertation section 6.1, levyPSO): heavy-tailed (Lévy-stable) random steps occasionally
/// make long jumps that help particles leave local minima. Box-constrained; the cost may return
/// +inf (or NaN) to reject a point.

#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Core>

namespace fracpp::identify {

/// Options of levy_pso(); validated by it.
struct PsoOptions {
  int particles = 30;          ///< swarm size, >= 2
  int iterations = 200;        ///< maximum number of swarm updates, >= 1
  double inertia = 0.72;       ///< velocity inertia w, in [0, 1)
  double cognitive = 1.49;     ///< attraction to the particle's best c1, >= 0
  double social = 1.49;        ///< attraction to the swarm's best c2, >= 0
  /// Index of the Lévy-stable steps, in (0, 2) (towards 2: fewer long jumps). Default 1.5.
  double levy_index = 1.5;
  /// Scale of the Lévy steps relative to the particle's distance from the swarm's best (at least
  /// 1e-6 of the box width), >= 0 (0 disables them).
  double levy_scale = 0.1;
  /// Stop when the best cost improved by less than ftol_rel (relative) over `stall` iterations.
  double ftol_rel = 1e-10;
  int stall = 40;
  std::uint64_t seed = 1;      ///< random seed: the search is reproducible
};

/// Result of levy_pso().
struct PsoResult {
  Eigen::VectorXd x;           ///< best point found
  double cost = 0.0;           ///< its cost
  int evaluations = 0;
  int iterations = 0;
  bool success = false;        ///< a finite cost was found
  std::string message;
};

using CostFunction = std::function<double(const Eigen::VectorXd&)>;

/// Scale sigma_u of a Lévy-stable step of index in (0, 2) by Mantegna's
/// algorithm (Mantegna 1994, Phys. Rev. E 49, 4677, eqs. (6)-(12) without the tail correction):
/// u / |v|^(1/index), u ~ N(0, sigma_u^2), v ~ N(0, 1).
double mantegna_sigma(double index);

/// Minimises `cost` over the box [lower, upper] (finite, lower < upper element-wise).
/// `initial` (empty or inside the box) seeds one particle. Velocity update per dimension:
///   v <- w v + c1 r1 (p - x) + c2 r2 (g - x) + levy_scale max(|x - g|, 1e-6 width) L,
/// r1, r2 ~ U(0, 1), L a Mantegna Lévy step; positions are reflected at the box.
/// Throws std::invalid_argument / std::domain_error on bad options or bounds.
PsoResult levy_pso(const CostFunction& cost, const Eigen::Ref<const Eigen::VectorXd>& lower,
                   const Eigen::Ref<const Eigen::VectorXd>& upper,
                   const Eigen::Ref<const Eigen::VectorXd>& initial = Eigen::VectorXd(),
                   const PsoOptions& options = {});

}  // namespace fracpp::identify
