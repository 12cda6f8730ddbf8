#pragma once
// The inspector's "why this contact": per tip, Eq. 5's terms at the frame's solution and solved
// again with that tip left out (physics/contact_optimizer.h, explainContactChoice). Pure: it
// formats, the optimiser computes.
#include <QString>

#include "physics/physics_options.h"
#include "pipeline/frame_result.h"

namespace hoi {

// An HTML table for a frame the physics ran on (empty otherwise; a note where the results file
// holds no required wrench). only_finger >= 0 shows that tip alone.
QString contactChoiceHtml(const FrameResult& result, const ContactOptimizerOptions& options, int only_finger = -1);

}  // namespace hoi
