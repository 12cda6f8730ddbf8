#include "physics/physics_options.h"

#include "io/option_fields.h"

namespace hoi {

void ContactStatusOptions::validate() const {
  OptionRangeCheck check("contact");
  describe(*this, check);
}
void ObjectDynamicsOptions::validate() const {
  OptionRangeCheck check("dynamics");
  describe(*this, check);
}
void ContactOptimizerOptions::validate() const {
  OptionRangeCheck check("optimizer");
  describe(*this, check);
}
void ConfidenceOptions::validate() const {
  OptionRangeCheck check("confidence");
  describe(*this, check);
}
void SlidePreventionOptions::validate() const {
  OptionRangeCheck check("slide");
  describe(*this, check);
}
void ContactEvaluationOptions::validate() const {
  OptionRangeCheck check("eval");
  describe(*this, check);
}

}  // namespace hoi
