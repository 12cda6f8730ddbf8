#pragma once
// The document of the workbench: the open sequence and the current frame. Views observe it
// through its signals; it never draws.
#include <QObject>
#include <QString>
#include <memory>

#include <optional>

#include "hand/hand_model.h"
#include "io/frame_source.h"
#include "object/triangle_mesh.h"
#include "synth/ground_truth.h"
#include "tracking/depth_preprocessing.h"

namespace hoi {

class Session : public QObject {
  Q_OBJECT
 public:
  explicit Session(QObject* parent = nullptr);
  ~Session() override;

  // Opens a sequence folder, .oni file or "device". Throws InputError (naming the file) and
  // leaves the previous sequence open on failure.
  void openSequence(const QString& spec);
  bool hasSequence() const { return source_ != nullptr; }
  const SequenceInfo& info() const;
  QString sequenceSpec() const { return spec_; }
  int frameCount() const;

  // Moves to frame `index` (clamped). Returns false and emits errorOccurred when that frame
  // cannot be read; the previous frame stays current.
  bool setCurrentFrame(int index);
  int currentFrameIndex() const { return current_index_; }
  const Frame& currentFrame() const { return current_frame_; }
  // Back-projected, filtered depth of the current frame (computed by core preprocessing).
  const DepthPointCloud& currentCloud() const { return preprocessor_.cloud(); }
  const DepthPreprocessOptions& preprocessOptions() const { return preprocessor_.options(); }

  // Ground truth of a generated sequence (ground_truth.json, hand.json, object.ply beside the
  // frames), when present. groundTruthFrame() is null for frames it does not cover.
  bool hasGroundTruth() const { return ground_truth_.has_value(); }
  const GroundTruthFrame* groundTruthFrame(int index) const;
  const std::optional<HandModel>& handModel() const { return hand_model_; }
  const TriangleMesh& objectMesh() const { return object_mesh_; }
  // Problems met while loading the optional ground truth (shown, not fatal).
  const QString& groundTruthWarning() const { return ground_truth_warning_; }

 signals:
  void sequenceOpened();
  void currentFrameChanged(int index);
  void errorOccurred(const QString& message);

 private:
  void loadGroundTruth();

  std::unique_ptr<FrameSource> source_;
  QString spec_;
  int current_index_ = -1;
  Frame current_frame_;
  DepthPreprocessor preprocessor_;  // holds the current frame's cloud
  std::optional<GroundTruth> ground_truth_;
  std::optional<HandModel> hand_model_;
  TriangleMesh object_mesh_;
  QString ground_truth_warning_;
  SequenceInfo no_sequence_info_;  // what info() returns while nothing is open
};

}  // namespace hoi
