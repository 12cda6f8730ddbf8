#pragma once
// The inspector's text for one frame: the run and frame, tracking health, Eq. 5's energies, the
// residual wrench, a table of the tips (distances, forces, cone margin, Eq. 12's confidence, the slide
// branch of Eqs. 13-14), the table's support contacts and the contact choice (contact_choice_text.h).
// Pure: it formats what the run computed.
#include <QString>
#include <string>

#include "physics/physics_options.h"

namespace hoi {

struct FrameResult;

struct InspectorInputs {
  std::string mode;             // the run's mode ("bl", "full", ...)
  bool re_solved = false;       // the tuning panel's re-solve, not the run's own result
  double friction_mu = kPaperFrictionMu;  // the parameters the frame was solved with
  ContactOptimizerOptions optimizer;
  double object_mass_kg = kPaperObjectMassKg;
  double gravity_m_s2 = kStandardGravityMS2;
  int only_finger = -1;         // >= 0: that tip alone (picked in 3D)
};
QString inspectorHtml(const FrameResult& result, const InspectorInputs& inputs);

}  // namespace hoi
