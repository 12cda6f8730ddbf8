#pragma once
// Options of the physics stages (paper Secs. 4.2-4.3) with the paper's defaults. Units are in the
// field names. Each validate() names the bad field and its range.
namespace hoi {

// The paper's object (Sec. 4.2: m_o = 0.2 kg, mu = 0.7) and standard gravity: the one place these
// defaults live; generated scenes, ground truth, results and views take them from here.
inline constexpr double kPaperObjectMassKg = 0.2;
inline constexpr double kPaperFrictionMu = 0.7;
inline constexpr double kStandardGravityMS2 = 9.81;

struct ContactStatusOptions {
  int tip_surface_samples = 64;  // Eq. 3: points sampled on each fingertip sphere
  void validate() const;
};

struct ObjectDynamicsOptions {
  double object_mass_kg = kPaperObjectMassKg;
  double gravity_m_s2 = kStandardGravityMS2;  // |g|; its direction is the refiner's (PhysicsRefiner::setGravityDirection)
  // Gravity's direction in the camera frame: against the normal of the support plane the tracker
  // fits to the first frame (a table is level), where one was found; else +y of the camera (y
  // down, a camera that looks horizontally). docs/method.md ("Gravity").
  bool gravity_from_support_plane = true;
  // The contacts must explain gravity only while the hand carries the object. The paper does not
  // model the table an object rests on; we switch the physics on for frames where
  // - the object is off its support: its lowest point (along gravity) is more than
  //   support_tolerance_m above where it was in the first frame (sequences start with the object
  //   resting, as the paper's do while the object is scanned); 0 disables this test; or
  // - the object moves: the mean centre of mass of the newer half of the last
  //   activation_window_frames differs by activation_motion_m from that of the older half (the
  //   means keep the tracker's pose noise from switching the physics on), or the mean rotation of
  //   the newer half differs by activation_rotation_rad from that of the older half.
  // activation_motion_m = 0 keeps the physics on in every frame.
  double activation_motion_m = 0.003;
  double activation_rotation_rad = 0.035;
  int activation_window_frames = 8;
  double support_tolerance_m = 0.005;
  // Support contacts (Eqs. 6-8 with the table): where the object's lowest points lie within
  // support_tolerance_m of its first-frame level, up to four of them (the extremes of that patch
  // along two level directions) push against gravity inside friction cones and never pull. With
  // them the physics may run in every frame (activation_motion_m = 0), the table carrying a
  // resting object. docs/method.md ("Support contacts").
  bool support_contacts = false;
  void validate() const;
};

// Eqs. 5-11. The paper gives no weights and no distance unit; docs/method.md records how these
// defaults were chosen.
struct ContactOptimizerOptions {
  double friction_mu = kPaperFrictionMu;
  double weight_force = 30.0;      // E_f, per N^2
  double weight_torque = 12000.0;  // E_m, per (N m)^2: w_f / (5 cm)^2, the objects' size as lever arm
  double weight_regularization = 0.1;   // E_reg
  double weight_tactile = 1.0;     // E_tac, per (mm N)^2 with the default unit
  double weight_smooth = 0.001;    // E_smo, per mm^2 with the default unit
  double distance_unit_m = 0.001;  // distances enter E_tac and E_smo in millimetres
  // Tips farther than this from the surface take no part (f_i = 0, d~_i = d_i): a hand approaching
  // an object resting on a table is not pulled onto it from afar.
  double max_candidate_distance_m = 0.05;
  // The solve (docs/method.md, "Solving Eq. 5"). false (the paper's): Levenberg-Marquardt from the
  // kinematic state (f = 0, d~ = d), then alternations of the exact d~ and the exact forces until the
  // energy settles. true: first the best contact set over every subset of the tips off the surface
  // (exact least forces per subset), then the alternations, then Levenberg-Marquardt only if they
  // did not settle.
  bool contact_set_search = false;
  int max_alternations = 50;
  int max_iterations = 15;  // Levenberg-Marquardt
  void validate() const;
};

struct ConfidenceOptions {
  int saturation_points = 75;        // Eq. 12: N_s = 75
  double surface_band_m = 0.003;     // Eq. 12: points within 3 mm of the tip sphere's surface
  // true: with the depth tracker, N counts only the points the segmentation labels as hand (the
  // object's surface under a touching tip is no evidence of where the finger is). false (the
  // paper's): every depth point. perturbed-gt and the workbench's re-solve of one frame have no
  // segmentation and count every point. docs/method.md: a tie on the dev split.
  bool hand_points_only = false;
  void validate() const;
};

struct SlidePreventionOptions {
  double alpha = 0.3;      // Eq. 14: F_N >= alpha G_o marks a loaded contact
  double beta_m = 0.005;   // Eq. 14: beta = 5 mm
  double gamma = 0.5;      // Eq. 14: smoothed slide blend
  void validate() const;
};

struct ContactEvaluationOptions {
  double contact_eps_m = 0.004;  // a tip within this distance of the surface is in contact (Table 2)
  void validate() const;
};

}  // namespace hoi
