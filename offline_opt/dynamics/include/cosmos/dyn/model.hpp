// Kinematic tree of the Cosmos biped in the paper's 16 coordinates (eq. 1), extracted
// once from a MuJoCo model (models/cosmos_opt.xml). After construction the model holds
// plain numbers only: no MuJoCo dependency in the dynamics below.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>

struct mjModel_;
typedef struct mjModel_ mjModel;

namespace cosmos {
namespace dyn {

/// Number of generalised coordinates and velocities (nq = nv = 16, paper eq. 1).
constexpr int kNv = 16;
/// Number of actuated joints (the 10 leg hinges, docs/CONVENTIONS.md order).
constexpr int kNj = 10;
/// Index of the first leg joint in q (q[kLegOffset + j] is leg joint j).
constexpr int kLegOffset = 6;

/// Coordinate indices in q / q̇ (metres for slides, radians for hinges).
enum Coord : int {
  kBaseX = 0, kBaseY, kBaseZ,           // torso position, world frame (slides)
  kBaseYaw, kBasePitch, kBaseRoll,      // torso orientation: R = Rz(yaw) Ry(pitch) Rx(roll)
  kLHipRoll, kLHipYaw, kLHipPitch, kLKnee, kLAnkle,
  kRHipRoll, kRHipYaw, kRHipPitch, kRKnee, kRAnkle
};

/// The named sites the optimiser uses (MuJoCo site names in the comments).
enum SiteId : int {
  kLSole = 0,   // "l_sole": centre of the left sole, on the ground when standing
  kRSole,       // "r_sole"
  kLAnkleFt,    // "l_ankle_ft": on the left ankle axis, in the foot body
  kRAnkleFt,    // "r_ankle_ft"
  kImu,         // "imu": torso
  kNumSites
};

/// MuJoCo joint names in coordinate order; from_mujoco checks the model against them.
extern const char* const kCoordNames[kNv];
/// MuJoCo site names in SiteId order.
extern const char* const kSiteNames[kNumSites];

/// Joint type of one coordinate.
enum class JointType : int { kSlide, kHinge };

/// One link per coordinate. Link i moves with coordinate i; its frame has its origin at
/// the joint anchor and is rotated with the body. Massless links model the torso's first
/// five coordinates (the torso's mass sits on link kBaseRoll).
struct Link {
  int parent = -1;                        // parent link index, -1 = world
  JointType type = JointType::kHinge;
  Eigen::Matrix3d rot_in_parent = Eigen::Matrix3d::Identity();  // fixed part, parent link frame
  Eigen::Vector3d pos_in_parent = Eigen::Vector3d::Zero();      // fixed part, m, parent link frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();              // unit, this link's frame
  double q0 = 0;           // reference (MuJoCo qpos0): the joint moves by q - q0
  double armature = 0;     // kg m^2 (hinge) or kg (slide), added to M's diagonal
  double mass = 0;         // kg of the rigid body welded to this link (0 if none)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           // m, this link's frame
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();   // kg m^2 about com, this link's frame
  // Derived by RobotModel::finalize() (from_mujoco calls it): shortcuts for speed.
  bool rot_identity = true;   // rot_in_parent == I exactly
  bool pos_zero = true;       // pos_in_parent == 0 exactly
  int axis_index = 2;         // 0/1/2 if axis is exactly +x/+y/+z, else -1
};

/// A site: a frame welded to a link.
struct Site {
  int link = -1;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();        // m, link frame
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();    // site axes in link frame
};

/// The whole robot. Links are topologically ordered (parent < child).
struct RobotModel {
  std::array<Link, kNv> links;
  std::array<Site, kNumSites> sites;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  // m/s^2, world frame
  double total_mass = 0;                                   // kg

  // Limits and actuation, read from the model too (for the NLP's bounds).
  std::array<double, kNv> q_lower{};     // jnt_range low, -inf if the joint is unlimited
  std::array<double, kNv> q_upper{};     // jnt_range high, +inf if unlimited
  std::array<double, kNv> gear{};        // actuator gear of the motor on coordinate i, 0 if none
  std::array<double, kNv> tau_lower{};   // N m, actuator ctrlrange * gear (0 if unactuated)
  std::array<double, kNv> tau_upper{};

  /// Extracts the tree from a compiled MuJoCo model. Returns false and fills *err with
  /// one line if the model is not the 16-coordinate Cosmos (wrong nq/nv, joint names or
  /// order, joint types, missing sites). Every number comes from the mjModel.
  static bool from_mujoco(const mjModel* m, RobotModel* out, std::string* err);
  /// Same; throws std::invalid_argument with that line on failure.
  static RobotModel from_mujoco(const mjModel* m);
  /// Recomputes the derived Link fields; call it after editing a model by hand.
  void finalize();
  /// Loads an MJCF file with mj_loadXML and calls from_mujoco. false + *err on failure.
  static bool load(const std::string& mjcf_path, RobotModel* out, std::string* err);
};

}  // namespace dyn
}  // namespace cosmos
