#pragma once
// Options of the physics stages (paper Secs. 4.2-4.3) with the paper's defaults. Units are in the
// field names. Each struct describes its fields once (describe: name, range, help; base/option_fields.h):
// validate() checks those ranges, naming the bad field, and the parameter registry binds them.
namespace hoi {

// The paper's object (Sec. 4.2: m_o = 0.2 kg, mu = 0.7) and standard gravity: the one place these
// defaults live; generated scenes, ground truth, results and views take them from here.
inline constexpr double kPaperObjectMassKg = 0.2;
inline constexpr double kPaperFrictionMu = 0.7;
inline constexpr double kStandardGravityMS2 = 9.81;
// The physical ranges of the object's properties: of the parameters, and of files that state them
// (ground_truth.json).
inline constexpr double kMinObjectMassKg = 1e-3, kMaxObjectMassKg = 100.0;
inline constexpr double kMaxFrictionMu = 5.0;
inline constexpr double kMaxGravityMS2 = 100.0;

struct ContactStatusOptions {
  int tip_surface_samples = 64;  // Eq. 3: points sampled on each fingertip sphere
  static constexpr const char* kParameterStage = "contact";  // its parameters are contact.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.integer("tip_surface_samples", self.tip_surface_samples, 4, 4096, "Eq. 3: samples on each fingertip sphere");
  }
  void validate() const;  // describe's ranges (base/option_fields.h)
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
  static constexpr const char* kParameterStage = "dynamics";  // its parameters are dynamics.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.real("object_mass_kg", self.object_mass_kg, kMinObjectMassKg, kMaxObjectMassKg, "Sec. 4.2: object mass m_o (paper 0.2 kg)");
    f.real("gravity_m_s2", self.gravity_m_s2, 0.0, kMaxGravityMS2, "magnitude of gravity (m/s^2)");
    f.flag("gravity_from_support_plane", self.gravity_from_support_plane,
           "gravity against the normal of the table the tracker fits (false: along camera +y)");
    f.real("activation_motion_m", self.activation_motion_m, 0.0, 1.0,
           "physics on while the object moved this much within the window (m); 0: always on");
    f.real("activation_rotation_rad", self.activation_rotation_rad, 0.0, 7.0, "... or turned this much (rad)");
    f.integer("activation_window_frames", self.activation_window_frames, 1, 10000, "window of the activation rule (frames)");
    f.real("support_tolerance_m", self.support_tolerance_m, 0.0, 1.0,
           "physics on while the object's lowest point is this far above its first-frame level (m); 0: off");
    f.flag("support_contacts", self.support_contacts,
           "the table pushes on the object's lowest points in Eqs. 6-8 (with activation_motion_m=0: physics in every frame)");
  }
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
  static constexpr const char* kParameterStage = "optimizer";  // its parameters are optimizer.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.real("friction_mu", self.friction_mu, 0.0, kMaxFrictionMu, "friction coefficient mu (paper 0.7)");
    f.real("weight_force", self.weight_force, 0.0, 1e6, "Eq. 6 weight of E_f");
    f.real("weight_torque", self.weight_torque, 0.0, 1e6, "Eq. 7 weight of E_m");
    f.real("weight_regularization", self.weight_regularization, 0.0, 1e6, "Eq. 9 weight of E_reg");
    f.real("weight_tactile", self.weight_tactile, 0.0, 1e6, "Eq. 10 weight of E_tac");
    f.real("weight_smooth", self.weight_smooth, 0.0, 1e6, "Eq. 11 weight of E_smo");
    f.real("distance_unit_m", self.distance_unit_m, 1e-6, 1.0, "unit of distances inside E_tac, E_smo (m)");
    f.real("max_candidate_distance_m", self.max_candidate_distance_m, 0.0, 1.0,
           "tips farther from the surface take no part in Eqs. 5-11 (m)");
    f.flag("contact_set_search", self.contact_set_search,
           "Eq. 5: search every contact set first (false: Levenberg-Marquardt from the kinematic state, as the paper)");
    f.integer("max_alternations", self.max_alternations, 1, 1000,
              "Eqs. 5-11: alternations of the exact d~ and the exact forces from the best contact set");
    f.integer("max_iterations", self.max_iterations, 1, 1000,
              "Eqs. 5-11: Levenberg-Marquardt iterations when the alternations did not settle");
  }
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
  static constexpr const char* kParameterStage = "confidence";  // its parameters are confidence.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.integer("saturation_points", self.saturation_points, 1, 100000, "Eq. 12: N_s (paper 75)");
    f.flag("hand_points_only", self.hand_points_only,
           "Eq. 12: count only the depth points the tracker segments as hand (false: every point)");
    f.real("surface_band_m", self.surface_band_m, 1e-5, 0.1, "Eq. 12: band around the tip sphere (paper 3 mm)");
  }
  void validate() const;
};

struct SlidePreventionOptions {
  double alpha = 0.3;      // Eq. 14: F_N >= alpha G_o marks a loaded contact
  double beta_m = 0.005;   // Eq. 14: beta = 5 mm
  double gamma = 0.5;      // Eq. 14: smoothed slide blend
  static constexpr const char* kParameterStage = "slide";  // its parameters are slide.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.real("alpha", self.alpha, 0.0, 100.0, "Eq. 14: loaded if F_N >= alpha G_o (paper 0.3)");
    f.real("beta_m", self.beta_m, 0.0, 1.0, "Eq. 14: beta (paper 5 mm)");
    f.real("gamma", self.gamma, 0.0, 1.0, "Eq. 14: smoothed-slide blend (paper 0.5)");
  }
  void validate() const;
};

struct ContactEvaluationOptions {
  double contact_eps_m = 0.004;  // a tip within this distance of the surface is in contact (Table 2)
  static constexpr const char* kParameterStage = "eval";  // its parameters are eval.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.real("contact_eps_m", self.contact_eps_m, 0.0, 0.1, "Table 2: a tip this close to the surface is in contact (m)");
  }
  void validate() const;
};

}  // namespace hoi
