#pragma once
// The demo scenario: a hand-like shape (palm and five capsule fingers) reaches a box, closes on
// it and carries it across the view. Short and made at run time, so that the workbench always
// has something to open. The real benchmark scenarios come with the sphere-mesh hand.
#include <vector>

#include "synth/primitive_scene.h"

namespace hoi {

struct DemoScenarioOptions {
  int frame_count = 40;
};

// Scene of frame `index` (0 .. frame_count-1), in the depth-camera frame (metres).
std::vector<ScenePrimitive> demoScene(int index, const DemoScenarioOptions& options);

}  // namespace hoi
