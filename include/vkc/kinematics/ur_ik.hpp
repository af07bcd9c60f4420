/// @file
/// @brief Closed-form inverse kinematics of a Universal Robots arm (UR5e and the other UR models of the same
/// structure): all eight branches — shoulder left/right, wrist up/down (flip), elbow up/down.
///
/// The paper's baselines find the arm at every waypoint with the authors' analytic UR IK and keep the solution
/// nearest the previous waypoint (Sec. IV-C; B1 and B2). This header gives that solver for vkc models.
///
/// Geometry (standard DH, as in models/husky_ur5e.urdf): \f$T_{06} = \prod_{i=1}^{6} R_z(\theta_i) T_z(d_i)
/// T_x(a_i) R_x(\alpha_i)\f$ with \f$\alpha = (\pi/2, 0, 0, \pi/2, -\pi/2, 0)\f$, \f$a_1 = a_4 = a_5 = a_6 = 0\f$,
/// \f$d_2 = d_3 = 0\f$; d1, a2, a3, d4, d5, d6 are read from the model (urIkGeometry()). Frame 0 is the parent link
/// of the first joint (`ur_base_link`), frame 6 the child link of the sixth (`wrist_3_link`, which `tool0`
/// equals). The solution, per branch:
/// - \f$\theta_1\f$: the wrist point \f$p_5 = p - d_6 z_6\f$ keeps the lateral offset \f$d_4\f$ from the arm's plane,
///   \f$-\sin\theta_1\, p_{5x} + \cos\theta_1\, p_{5y} = -d_4\f$ (two roots: the shoulder branch);
/// - \f$\theta_5\f$: \f$\cos\theta_5 = \sin\theta_1 z_{6x} - \cos\theta_1 z_{6y}\f$ (two roots: the wrist branch);
/// - \f$\theta_6\f$ from the x and y axes of the target along the same direction (free when \f$\sin\theta_5 = 0\f$);
/// - \f$\theta_2, \theta_3, \theta_4\f$ from the planar three-link arm that remains (two roots of
///   \f$\cos\theta_3\f$: the elbow branch).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/model/model.hpp"

namespace vkc {

/// @brief The UR arm's six joint names, base to wrist (the names in models/husky_ur5e.urdf).
/// @return shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint.
inline const std::array<std::string, 6>& ur5eJointNames() {
  static const std::array<std::string, 6> names = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                                    "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  return names;
}

/// @brief The geometry of a UR arm read from a model: DH lengths, joint limits and where the joints sit in q.
struct UrIkGeometry {
  double d1 = 0.0;  ///< shoulder height (m)
  double a2 = 0.0;  ///< upper arm length (m; negative for UR arms)
  double a3 = 0.0;  ///< forearm length (m; negative for UR arms)
  double d4 = 0.0;  ///< wrist 1 lateral offset (m)
  double d5 = 0.0;  ///< wrist 2 offset (m)
  double d6 = 0.0;  ///< wrist 3 to flange (m)
  std::array<int, 6> q_index{};           ///< each joint's entry in the model's q
  Eigen::Matrix<double, 6, 1> lower;      ///< position limits (rad)
  Eigen::Matrix<double, 6, 1> upper;      ///< position limits (rad)
  int base_link = -1;    ///< link index of frame 0 (`ur_base_link`), the parent of the first joint
  int flange_link = -1;  ///< link index of frame 6 (`wrist_3_link` = `tool0`), the child of the sixth joint
};

namespace detail {

// Read a_{i-1}, alpha_{i-1}, d_i from a joint's origin Tx(a) Rx(alpha) Tz(d) (urdf convention of husky_ur5e.urdf)
// and check that alpha is the expected one; throws naming the joint.
inline Eigen::Vector2d urJointAD(const Model& m, int j, double alpha) {
  const std::string& name = m.joint(j).name;
  check(m.jointType(j) == JointType::Revolute || m.jointType(j) == JointType::Continuous, "urIkGeometry: joint '",
        name, "' is ", toString(m.jointType(j)), ", expected revolute");
  check((m.jointAxis(j) - Eigen::Vector3d::UnitZ()).norm() < 1e-9, "urIkGeometry: joint '", name, "' has axis (",
        m.jointAxis(j).transpose(), "), expected (0 0 1) (UR DH frames)");
  check(!m.jointHasPost(j) || m.jointPost(j).matrix().isIdentity(1e-9), "urIkGeometry: joint '", name,
        "' has a post transform (an inverted joint?), expected a URDF joint");
  const Eigen::Isometry3d A(m.jointOrigin(j).matrix());
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
  check((A.linear() - Rx).norm() < 1e-9, "urIkGeometry: joint '", name, "' origin rotation is not Rx(", alpha,
        ") as the UR geometry needs");
  const Eigen::Vector3d t = A.translation();
  const double d = -t.y() * std::sin(alpha) + t.z() * std::cos(alpha);
  check((t - Eigen::Vector3d(t.x(), -d * std::sin(alpha), d * std::cos(alpha))).norm() < 1e-9, "urIkGeometry: joint '",
        name, "' origin offset (", t.transpose(), ") is not Tx(a) Rx(alpha) Tz(d)");
  return {t.x(), d};
}

}  // namespace detail

/// @brief Read and check the UR geometry of a model (a robot, a VKC chain or a scene model holding the arm).
///
/// Each joint's origin must be \f$T_x(a_{i-1}) R_x(\alpha_{i-1}) T_z(d_i)\f$ about z with the UR pattern
/// \f$\alpha_0..\alpha_5 = (0, \pi/2, 0, 0, \pi/2, -\pi/2)\f$, \f$a_0 = a_1 = a_4 = a_5 = 0\f$ and \f$d_2 = d_3 = 0\f$
/// (models/husky_ur5e.urdf documents this); the six joints must form a serial chain (each the parent joint of the
/// next one's parent link). The lengths are whatever the model says (a UR3e/UR10e works too).
/// @param model the model.
/// @param joints the six joint names, base to wrist (default: ur5eJointNames()).
/// @return the geometry.
/// @throws vkc::InvalidArgument naming the joint that is missing, not movable or does not match the UR geometry.
inline UrIkGeometry urIkGeometry(const Model& model, const std::array<std::string, 6>& joints = ur5eJointNames()) {
  static const double alpha[6] = {0.0, M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2};
  UrIkGeometry g;
  Eigen::Vector2d ad[6];
  int prev_child = -1;
  for (int i = 0; i < 6; ++i) {
    check(model.hasJoint(joints[i]), "urIkGeometry: model '", model.name(), "' has no joint '", joints[i], "'");
    const int j = model.jointIndex(joints[i]);
    check(model.jointQIndex(j) >= 0, "urIkGeometry: joint '", joints[i], "' is not movable");
    const int parent = model.linkIndex(model.joint(j).parent);
    // (the message's arguments are evaluated even when the check passes: never index joints[-1])
    check(i == 0 || parent == prev_child, "urIkGeometry: joint '", joints[i], "' does not follow '",
          joints[i == 0 ? 0 : i - 1], "' (its parent link is '", model.joint(j).parent, "')");
    if (i == 0) g.base_link = parent;
    prev_child = model.linkIndex(model.joint(j).child);
    ad[i] = detail::urJointAD(model, j, alpha[i]);
    g.q_index[i] = model.jointQIndex(j);
    g.lower[i] = model.lowerLimits()[g.q_index[i]];
    g.upper[i] = model.upperLimits()[g.q_index[i]];
  }
  g.flange_link = prev_child;
  const int zero_a[4] = {0, 1, 4, 5}, zero_d[2] = {1, 2};
  for (int i : zero_a)
    check(std::abs(ad[i][0]) < 1e-9, "urIkGeometry: joint '", joints[i], "' has a_", i, " = ", ad[i][0],
          ", expected 0 (UR geometry)");
  for (int i : zero_d)
    check(std::abs(ad[i][1]) < 1e-9, "urIkGeometry: joint '", joints[i], "' has d_", i + 1, " = ", ad[i][1],
          ", expected 0 (UR geometry)");
  g.d1 = ad[0][1], g.a2 = ad[2][0], g.a3 = ad[3][0], g.d4 = ad[3][1], g.d5 = ad[4][1], g.d6 = ad[5][1];
  check(std::abs(g.a2) > 1e-6 && std::abs(g.a3) > 1e-6 && std::abs(g.d6) > 1e-6, "urIkGeometry: joints '", joints[2],
        "', '", joints[3], "', '", joints[5], "': a2, a3 and d6 must be non-zero, got ", g.a2, ", ", g.a3, ", ", g.d6);
  return g;
}

/// @brief The flange pose in frame 0 by the DH product (the closed form's own forward kinematics).
/// @param g the geometry.
/// @param q the six joint angles (rad), base to wrist.
/// @return \f$T_{06}\f$: `wrist_3_link` (= `tool0`) in `ur_base_link`.
inline Eigen::Isometry3d urForwardKinematics(const UrIkGeometry& g, const Eigen::Matrix<double, 6, 1>& q) {
  const double a[6] = {0, g.a2, g.a3, 0, 0, 0}, d[6] = {g.d1, 0, 0, g.d4, g.d5, g.d6};
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i)
    T = T * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(a[i], 0, d[i]) *
        Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX());
  return T;
}

/// @brief Outcome of solveUrIk().
enum class UrIkStatus {
  Success,        ///< at least one solution within the joint limits, none of the special cases below
  Singular,       ///< solutions returned, but the target is at a singularity (see UrIkResult::reason)
  OutOfReach,     ///< no branch reaches the target (too far, or inside the shoulder's offset cylinder)
  OutsideLimits,  ///< the target is reachable, but every solution leaves a joint's limits
  InvalidTarget   ///< the target pose has non-finite entries or a rotation that is not orthonormal
};

/// @brief Name of a UrIkStatus.
/// @param s the status.
/// @return e.g. "OutOfReach".
inline const char* toString(UrIkStatus s) {
  switch (s) {
    case UrIkStatus::Success: return "Success";
    case UrIkStatus::Singular: return "Singular";
    case UrIkStatus::OutOfReach: return "OutOfReach";
    case UrIkStatus::OutsideLimits: return "OutsideLimits";
    case UrIkStatus::InvalidTarget: return "InvalidTarget";
  }
  return "unknown";
}

/// @brief One IK solution: six joint angles (rad, base to wrist, within the limits) and its branch.
struct UrIkSolution {
  Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::Zero();  ///< joint angles (rad)
  int branch = 0;  ///< bit 0: second shoulder root; bit 1: second wrist root (flip); bit 2: second elbow root
};

/// @brief Result of solveUrIk(): every distinct solution within the joint limits, and what limited them.
struct UrIkResult {
  UrIkStatus status = UrIkStatus::InvalidTarget;  ///< outcome
  std::string reason;                              ///< why not Success (empty on Success)
  std::vector<UrIkSolution> solutions;             ///< distinct solutions within the limits (up to 8)
  bool wrist_singular = false;     ///< \f$\sin\theta_5 \approx 0\f$: \f$\theta_6\f$ was set to its reference value
  bool shoulder_singular = false;  ///< the wrist point on the boundary of the shoulder's reach (shoulder roots merge)
  bool elbow_singular = false;     ///< the arm stretched or folded (elbow roots merge)
  /// @brief Whether there is at least one solution.
  /// @return `!solutions.empty()`.
  bool found() const { return !solutions.empty(); }
};

/// @brief Tolerances of solveUrIk().
struct UrIkOptions {
  /// \f$|\sin\theta_5|\f$ below this is the wrist singularity (the axes of joints 2, 3, 4 and 6 parallel):
  /// \f$\theta_6\f$ is then set to the reference. \f$\sin\theta_5\f$ is computed to about 1e-16 from the target's x
  /// and y axes, so \f$\theta_6\f$ is well defined above this value (a wrong \f$\theta_6\f$ below it moves the
  /// flange by less than pi times this value). Raise it to treat near-singular targets as singular: the wrist is
  /// then held continuous (theta6 at the reference) at the price of a pose error up to 4 |sin theta5|; the
  /// baselines do (BaselineOptions::ur_ik), since a target 1e-7 off the singularity otherwise swings theta4 and
  /// theta6 by the noise in its orientation.
  double singular_epsilon = 1e-10;
  /// A solution is kept only if its DH forward kinematics meets the target to this (m, and rad for the rotation
  /// Frobenius norm); guards the clamped roots at the edge of the workspace.
  double verify_tolerance = 1e-7;
};

namespace detail {

// theta + 2 pi k nearest `ref` within [lo, hi] (1e-12 slack); false if no representative lies within the limits.
inline bool wrapIntoLimits(double theta, double ref, double lo, double hi, double& out) {
  const double two_pi = 2 * M_PI;
  double best = 0.0, best_d = std::numeric_limits<double>::infinity();
  const double k0 = std::round((ref - theta) / two_pi);
  for (double k = k0 - 2; k <= k0 + 2; k += 1) {
    const double v = theta + k * two_pi;
    if (v < lo - 1e-12 || v > hi + 1e-12) continue;
    if (std::abs(v - ref) < best_d) best_d = std::abs(v - ref), best = std::clamp(v, lo, hi);
  }
  out = best;
  return std::isfinite(best_d);
}

// theta2..theta4 of one branch from the target T and theta1, theta5, theta6; false if the planar arm cannot reach.
inline bool urPlanarArm(const UrIkGeometry& g, const Eigen::Isometry3d& T, double th1, double th5, double th6,
                        int elbow, Eigen::Matrix<double, 6, 1>& q, bool& elbow_singular) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const Eigen::Isometry3d T01 = Eigen::Translation3d(0, 0, g.d1) * AngleAxisd(th1, Vector3d::UnitZ()) *
                                AngleAxisd(M_PI / 2, Vector3d::UnitX());
  const Eigen::Isometry3d T46 = AngleAxisd(th5, Vector3d::UnitZ()) * Eigen::Translation3d(0, 0, g.d5) *
                                AngleAxisd(-M_PI / 2, Vector3d::UnitX()) * AngleAxisd(th6, Vector3d::UnitZ()) *
                                Eigen::Translation3d(0, 0, g.d6);
  // M = Rz(th2) Tx(a2) Rz(th3) Tx(a3) Rz(th4): the planar three-link arm in frame 1
  const Eigen::Isometry3d M = T01.inverse() * T * T46.inverse() * AngleAxisd(-M_PI / 2, Vector3d::UnitX()) *
                              Eigen::Translation3d(0, 0, -g.d4);
  const double px = M.translation().x(), py = M.translation().y();
  double c3 = (px * px + py * py - g.a2 * g.a2 - g.a3 * g.a3) / (2 * g.a2 * g.a3);
  if (std::abs(c3) > 1.0 + 1e-9) return false;
  if (std::abs(c3) > 1.0 - 1e-12) elbow_singular = true;
  c3 = std::clamp(c3, -1.0, 1.0);
  const double th3 = (elbow ? -1.0 : 1.0) * std::acos(c3), s3 = std::sin(th3);
  const double th2 = std::atan2(py, px) - std::atan2(g.a3 * s3, g.a2 + g.a3 * c3);
  const double th234 = std::atan2(M.linear()(1, 0), M.linear()(0, 0));
  q << th1, th2, th3, th234 - th2 - th3, th5, th6;
  return true;
}

// The wrist-free roots theta1 (two) of -sin(t) p5x + cos(t) p5y = -d4; false if the wrist point is inside the
// shoulder's offset cylinder.
inline bool urShoulderRoots(const UrIkGeometry& g, const Eigen::Vector3d& p5, double th1[2], bool& singular) {
  const double A = p5.y(), B = -p5.x(), R = std::hypot(A, B);
  if (R < std::abs(g.d4) - 1e-12 || R < 1e-12) return false;
  const double c = std::clamp(-g.d4 / R, -1.0, 1.0);
  if (std::abs(R - std::abs(g.d4)) < 1e-9) singular = true;
  const double phi = std::atan2(B, A), w = std::acos(c);
  th1[0] = phi + w;
  th1[1] = phi - w;
  return true;
}

// Wrap a raw solution into the limits nearest `ref`, check it by the DH forward kinematics, and append it unless an
// equal one is already there.
inline void urKeepSolution(const UrIkGeometry& g, const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& raw,
                           const Eigen::Matrix<double, 6, 1>& ref, int branch, double tol, UrIkResult& r, bool& limited) {
  UrIkSolution s;
  s.branch = branch;
  for (int i = 0; i < 6; ++i)
    if (!wrapIntoLimits(raw[i], ref[i], g.lower[i], g.upper[i], s.q[i])) {
      limited = true;
      return;
    }
  const Eigen::Isometry3d F = urForwardKinematics(g, s.q);
  if ((F.translation() - T.translation()).norm() > tol || (F.linear() - T.linear()).norm() > tol) return;
  for (const UrIkSolution& o : r.solutions)
    if ((o.q - s.q).cwiseAbs().maxCoeff() < 1e-9) return;
  r.solutions.push_back(s);
}

// The status of a finished solveUrIk(): Success, Singular (with solutions) or why there are none.
inline UrIkResult urIkJudge(UrIkResult& r, bool limited) {
  if (r.solutions.empty()) {
    r.status = limited ? UrIkStatus::OutsideLimits : UrIkStatus::OutOfReach;
    r.reason = limited ? "solveUrIk: the target is reachable, but every solution leaves a joint's limits"
                       : "solveUrIk: the target is beyond the arm's reach (no elbow angle closes the arm)";
    return r;
  }
  if (r.wrist_singular || r.shoulder_singular || r.elbow_singular) {
    r.status = UrIkStatus::Singular;
    r.reason = cat("solveUrIk: singular target:", r.wrist_singular ? " wrist (sin theta5 = 0, theta6 set to the reference)" : "",
                   r.shoulder_singular ? " shoulder (the two shoulder roots merge)" : "",
                   r.elbow_singular ? " elbow (the arm stretched or folded)" : "");
    return r;
  }
  r.status = UrIkStatus::Success;
  return r;
}

}  // namespace detail

/// @brief Every solution of the UR inverse kinematics for a flange pose (the authors' analytic IK of the paper's
/// baselines, Sec. IV-C).
///
/// Eight branches (shoulder x wrist x elbow); each angle is wrapped by multiples of 2 pi into its joint's limits,
/// choosing the representative nearest `reference` (so a joint with a range over 2 pi takes the turn nearest the
/// reference); a branch with a joint that fits no representative is dropped (OutsideLimits if all are). At the wrist
/// singularity \f$\theta_6\f$ is free and set to `reference[5]` (status Singular; UrIkOptions::singular_epsilon).
/// Solutions equal to 1e-9 rad are kept once, so a generic pose gives 8 minus the branches that do not reach (the
/// elbow cannot close) and those outside the limits. Never returns NaN.
/// @param g the geometry (urIkGeometry()).
/// @param T_base_flange the target: `wrist_3_link` (= `tool0`) in frame 0 (`ur_base_link`), metres.
/// @param reference the configuration the wrapping prefers (rad; e.g. the previous waypoint's arm).
/// @param options tolerances.
/// @return the solutions and the status.
inline UrIkResult solveUrIk(const UrIkGeometry& g, const Eigen::Isometry3d& T_base_flange,
                            const Eigen::Matrix<double, 6, 1>& reference = Eigen::Matrix<double, 6, 1>::Zero(),
                            const UrIkOptions& options = {}) {
  UrIkResult r;
  const Eigen::Isometry3d& T = T_base_flange;
  if (!T.matrix().allFinite() || !reference.allFinite() ||
      (T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm() > 1e-6) {
    r.reason = "solveUrIk: the target (or the reference) has non-finite entries or a non-orthonormal rotation";
    return r;
  }
  const Eigen::Vector3d x6 = T.linear().col(0), y6 = T.linear().col(1), z6 = T.linear().col(2);
  double th1[2];
  bool limited = false;
  if (!detail::urShoulderRoots(g, T.translation() - g.d6 * z6, th1, r.shoulder_singular)) {
    r.status = UrIkStatus::OutOfReach;
    r.reason = detail::cat("solveUrIk: the wrist point is within ", std::abs(g.d4),
                           " m of the shoulder axis (inside the shoulder's offset cylinder)");
    return r;
  }
  for (int sh = 0; sh < 2; ++sh) {
    const double s1 = std::sin(th1[sh]), c1 = std::cos(th1[sh]);
    // along y' = (-s1, c1, 0): z6 gives -cos(theta5), x6 gives -sin(theta5) cos(theta6), y6 sin(theta5) sin(theta6)
    const double c5 = s1 * z6.x() - c1 * z6.y(), yx = -s1 * x6.x() + c1 * x6.y(), yy = -s1 * y6.x() + c1 * y6.y();
    const double s5_abs = std::hypot(yx, yy);  // accurate near theta5 = 0 or pi, where acos(c5) is not
    for (int wr = 0; wr < 2; ++wr) {
      const double s5 = (wr ? -1.0 : 1.0) * s5_abs, th5 = std::atan2(s5, c5);
      double th6 = reference[5], tol = options.verify_tolerance;
      if (s5_abs < options.singular_epsilon) {  // theta5 = 0 or pi: theta6 turns about the axis of joints 2-4
        r.wrist_singular = true;
        tol += 4.0 * s5_abs;  // what theta6 = reference cannot reproduce off the exact singularity
      } else {
        th6 = std::atan2(yy / s5, -yx / s5);
      }
      for (int el = 0; el < 2; ++el) {
        Eigen::Matrix<double, 6, 1> q;
        if (detail::urPlanarArm(g, T, th1[sh], th5, th6, el, q, r.elbow_singular))
          detail::urKeepSolution(g, T, q, reference, sh | (wr << 1) | (el << 2), tol, r, limited);
      }
    }
  }
  return detail::urIkJudge(r, limited);
}

/// @brief The fixed transform from the flange (frame 6, `wrist_3_link`) to a link carried rigidly by it, e.g.
/// `ee_link` (the grasp point, 0.12 m along tool0's z on the Husky + UR5e), read from the model.
/// @param model the model the geometry was read from.
/// @param g the geometry.
/// @param link the link; the joints between the flange and it must all be fixed.
/// @return \f$T_{6,link}\f$.
/// @throws vkc::InvalidArgument naming the link if it is unknown, not below the flange, or behind a movable joint.
inline Eigen::Isometry3d urFlangeToLink(const Model& model, const UrIkGeometry& g, const std::string& link) {
  check(model.hasLink(link), "urFlangeToLink: model '", model.name(), "' has no link '", link, "'");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  int i = model.linkIndex(link);
  while (i != g.flange_link) {
    check(i != model.rootLink(), "urFlangeToLink: link '", link, "' is not carried by the flange '",
          model.link(g.flange_link).name, "'");
    const int j = model.parentJoint(i);
    check(model.jointType(j) == JointType::Fixed, "urFlangeToLink: joint '", model.joint(j).name,
          "' between the flange and '", link, "' is not fixed");
    T = Eigen::Isometry3d(model.jointOrigin(j).matrix()) * Eigen::Isometry3d(model.jointPost(j).matrix()) * T;
    i = model.parentLink(i);
  }
  return T;
}

/// @brief solveUrIk() for a target of another link carried by the flange (e.g. `ee_link`):
/// the flange target is \f$T_{0,link}\, T_{6,link}^{-1}\f$.
/// @param g the geometry.
/// @param T_base_link the target pose of the link in frame 0 (`ur_base_link`).
/// @param T_flange_link the flange-to-link transform (urFlangeToLink()).
/// @param reference the configuration the wrapping prefers (rad).
/// @param options tolerances.
/// @return as solveUrIk().
inline UrIkResult solveUrIkForLink(const UrIkGeometry& g, const Eigen::Isometry3d& T_base_link,
                                   const Eigen::Isometry3d& T_flange_link,
                                   const Eigen::Matrix<double, 6, 1>& reference = Eigen::Matrix<double, 6, 1>::Zero(),
                                   const UrIkOptions& options = {}) {
  return solveUrIk(g, T_base_link * T_flange_link.inverse(), reference, options);
}

/// @brief The solution nearest a reference configuration in the weighted Euclidean joint distance
/// \f$\sum_i w_i (q_i - q_{ref,i})^2\f$ (all weights 1, the default: the plain Euclidean distance). The baselines
/// use it with the previous waypoint's arm as the reference (continuity, Sec. IV-C).
/// @param solutions the solutions (UrIkResult::solutions).
/// @param reference the reference (rad).
/// @param weights per-joint weights (>= 0, finite); raise a joint's weight to prefer moving it less.
/// @return the index of the nearest solution (the first of equals), -1 if there are none.
/// @throws vkc::InvalidArgument for a negative or non-finite weight.
inline int nearestUrIkSolution(const std::vector<UrIkSolution>& solutions, const Eigen::Matrix<double, 6, 1>& reference,
                               const Eigen::Matrix<double, 6, 1>& weights = Eigen::Matrix<double, 6, 1>::Ones()) {
  for (int i = 0; i < 6; ++i)
    check(weights[i] >= 0.0 && std::isfinite(weights[i]), "nearestUrIkSolution: weights[", i,
          "] must be finite and >= 0, got ", weights[i]);
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < solutions.size(); ++k) {
    const double d = (solutions[k].q - reference).cwiseAbs2().dot(weights);
    if (d < best_d) best_d = d, best = static_cast<int>(k);
  }
  return best;
}

}  // namespace vkc
