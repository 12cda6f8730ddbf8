#include "physics/physics_options.h"

#include "base/option_fields.h"

namespace hoi {

void ContactStatusOptions::validate() const {
  checkOptionRanges(*this);
}
void ObjectDynamicsOptions::validate() const {
  checkOptionRanges(*this);
}
void ContactOptimizerOptions::validate() const {
  checkOptionRanges(*this);
}
void ConfidenceOptions::validate() const {
  checkOptionRanges(*this);
}
void SlidePreventionOptions::validate() const {
  checkOptionRanges(*this);
}
void ContactEvaluationOptions::validate() const {
  checkOptionRanges(*this);
}

}  // namespace hoi
