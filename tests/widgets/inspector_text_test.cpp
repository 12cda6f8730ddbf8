// widgets/inspector_text.h and the timeline's event markers: formatting only.
#include <gtest/gtest.h>

#include "pipeline/frame_result.h"
#include "widgets/inspector_text.h"
#include "widgets/timeline_widget.h"

namespace hoi {
namespace {

TEST(InspectorText, NamesTheRunTheFrameItsHealthAndEachTip) {
  FrameResult r;
  r.index = 12;
  r.physics_active = true;
  r.lost = true;
  r.hand_explained_ratio = 0.42;
  r.tips[0].optimized.normal_force_n = 1.25;
  InspectorInputs in;
  in.mode = "full";
  in.re_solved = true;
  const QString html = inspectorHtml(r, in);
  EXPECT_TRUE(html.contains("<b>full</b>")) << html.toStdString();
  EXPECT_TRUE(html.contains("frame 12, physics on"));
  EXPECT_TRUE(html.contains("re-solved with the tuning panel"));
  EXPECT_TRUE(html.contains("explains 42 % of the hand points"));
  for (const char* finger : {"thumb", "index", "middle", "ring", "pinky"}) EXPECT_TRUE(html.contains(finger)) << finger;
  EXPECT_TRUE(html.contains("1.250"));
  EXPECT_FALSE(html.contains("the table:"));  // no support contacts
  in.only_finger = 2;
  const QString one = inspectorHtml(r, in);
  EXPECT_TRUE(one.contains("middle"));
  EXPECT_FALSE(one.contains("<td>thumb</td>"));
  EXPECT_TRUE(one.contains("picked in 3D"));
}

TEST(InspectorText, TheTableLineSumsTheSupportsAgainstTheWeight) {
  FrameResult r;
  r.physics_active = true;
  for (double push : {0.5, 1.0}) {
    SupportResult s;
    s.optimized.normal_force_n = push;
    r.supports.push_back(s);
  }
  InspectorInputs in;
  in.object_mass_kg = 0.2;
  in.gravity_m_s2 = 10.0;
  EXPECT_TRUE(inspectorHtml(r, in).contains("2 support contacts push 1.500 N against gravity (weight 2.000 N)"));
}

TEST(TimelineMarkers, OneMarkerPerEventInItsKindsColour) {
  const std::vector<FrameEvent> events = {{3, FrameEventKind::kImplausible}, {3, FrameEventKind::kContactChange},
                                          {9, FrameEventKind::kRecovered}};
  const auto markers = frameEventMarkers(events);
  ASSERT_EQ(markers.size(), 3u);
  EXPECT_EQ(markers[0].frame, 3);
  EXPECT_NE(markers[0].colour, markers[1].colour);
  EXPECT_EQ(markers[2].tip, QString(frameEventName(FrameEventKind::kRecovered)));
}

}  // namespace
}  // namespace hoi
