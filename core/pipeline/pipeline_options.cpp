#include "pipeline/pipeline_options.h"

#include <cmath>

#include "base/error.h"
#include "base/option_fields.h"

namespace hoi {

void PerturbationOptions::validate() const {
  checkOptionRanges(*this);
}

void PipelineOptions::validate() const {
  preprocess.validate();
  contact.validate();
  dynamics.validate();
  optimizer.validate();
  confidence.validate();
  slide.validate();
  ik.validate();
  eval.validate();
  calibrate.validate();
  perturb.validate();
  tracker.validate();
}

ParameterRegistry makeParameterRegistry(PipelineOptions& o) {
  ParameterRegistry r;
  registerOptions(r, o.preprocess);
  registerOptions(r, o.contact);
  registerOptions(r, o.dynamics);
  registerOptions(r, o.optimizer);
  registerOptions(r, o.confidence);
  registerOptions(r, o.slide);
  registerOptions(r, o.ik);
  registerOptions(r, o.eval);
  registerOptions(r, o.perturb);
  // Stage I (the depth tracker).
  TrackerOptions& t = o.tracker;
  registerOptions(r, t.segment);
  registerOptions(r, t.object_icp);
  registerOptions(r, t.hand_icp);
  registerOptions(r, t.tsdf);
  registerOptions(r, t);
  registerOptions(r, t.detect);
  registerOptions(r, o.calibrate);
  registerOptions(r, t.completion);
  registerOptions(r, t.nonrigid);
  return r;
}

}  // namespace hoi
