#include "pipeline/pipeline_options.h"

#include <cmath>

#include "io/error.h"
#include "io/option_fields.h"

namespace hoi {

void PerturbationOptions::validate() const {
  OptionRangeCheck check("perturb");
  describe(*this, check);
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
  registerOptions(r, "preprocess", o.preprocess);
  registerOptions(r, "contact", o.contact);
  registerOptions(r, "dynamics", o.dynamics);
  registerOptions(r, "optimizer", o.optimizer);
  registerOptions(r, "confidence", o.confidence);
  registerOptions(r, "slide", o.slide);
  registerOptions(r, "ik", o.ik);
  registerOptions(r, "eval", o.eval);
  registerOptions(r, "perturb", o.perturb);
  // Stage I (the depth tracker).
  TrackerOptions& t = o.tracker;
  registerOptions(r, "segment", t.segment);
  registerOptions(r, "object_icp", t.object_icp);
  registerOptions(r, "hand_icp", t.hand_icp);
  registerOptions(r, "tsdf", t.tsdf);
  registerOptions(r, "tracker", t);
  registerOptions(r, "detect", t.detect);
  registerOptions(r, "calibrate", o.calibrate);
  registerOptions(r, "tracker", t.completion);
  return r;
}

}  // namespace hoi
