#pragma once
// The document of the workbench. Views observe it through its signals; it never draws. It holds
// the open sequence and its current frame, and one model per concern, each without Qt and tested
// on its own:
//   SequenceTruth (ground_truth.json and its models)   LoadedRuns (one run per mode)
//   Tuning (the parameter registry, the re-solve)        LiveCapture (stream, recording, live tracker)
//   BackgroundRun (Apply to the sequence)                SequenceLabels (the fingertip labels)
// Session turns their changes into signals and reports their errors.
#include <QObject>
#include <QTimer>
#include <QString>
#include <memory>
#include <vector>

#include <optional>

#include "eval/label_editor.h"
#include "hand/hand_model.h"
#include "object/object_shape.h"
#include "pipeline/pipeline_options.h"
#include "pipeline/tracking_pipeline.h"
#include "pipeline/results_io.h"
#include "base/error.h"
#include "io/frame_source.h"
#include "io/sequence_folder.h"
#include "geometry/triangle_mesh.h"
#include "io/ground_truth.h"
#include "tracking/depth_preprocessing.h"
#include "widgets/background_run.h"
#include "widgets/frame_prefetcher.h"
#include "widgets/live_capture.h"
#include "widgets/loaded_runs.h"
#include "widgets/sequence_labels.h"
#include "widgets/sequence_truth.h"
#include "widgets/tuning.h"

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
  const Frame& currentFrame() const { return current_ ? current_->frame : no_frame_.frame; }
  // Back-projected, filtered depth of the current frame (computed by core preprocessing).
  const DepthPointCloud& currentCloud() const { return current_ ? current_->cloud : no_frame_.cloud; }
  // The same cloud, shared with the frame that holds it (null before a frame is shown).
  std::shared_ptr<const DepthPointCloud> sharedCurrentCloud() const {
    return current_ ? std::shared_ptr<const DepthPointCloud>(current_, &current_->cloud) : nullptr;
  }
  // The current frame's images as the 2D views draw them (colour-mapped depth; colour, null without).
  const QImage& currentDepthImage() const { return current_ ? current_->depth_image : no_frame_.depth_image; }
  const QImage& currentColorImage() const { return current_ ? current_->color_image : no_frame_.color_image; }
  // Frames of a sequence folder are prepared ahead on a worker thread (null for streams).
  const FramePrefetcher* prefetcher() const { return prefetcher_.get(); }
  const DepthPreprocessOptions& preprocessOptions() const { return preprocessor_.options(); }

  // Ground truth of a generated sequence (ground_truth.json, hand.json, object.ply beside the
  // frames), when present. groundTruthFrame() is null for frames it does not cover.
  bool hasGroundTruth() const { return truth_.ground_truth.has_value(); }
  const GroundTruth* groundTruth() const { return truth_.ground_truth ? &*truth_.ground_truth : nullptr; }
  const GroundTruthFrame* groundTruthFrame(int index) const;
  const std::optional<HandModel>& handModel() const { return truth_.hand; }
  const TriangleMesh& objectMesh() const { return truth_.object_mesh; }
  // The sequence's own object (the ground truth's), whatever model a run used: what the physical
  // metrics measure the hand's penetration against. Null without a ground truth.
  const ObjectShape* sequenceObject() const { return truth_.object.get(); }
  // Problems met while loading the optional ground truth (shown, not fatal).
  QString groundTruthWarning() const { return QString::fromStdString(truth_.warning); }

  // Results of each mode (results.json of `hoi run`); a file of a mode already loaded replaces it.
  // Throws InputError naming the file; nothing changes then.
  void loadResults(const QString& path);
  // The loaded runs, one per mode: runs()[k].summary for the metrics, .full for everything the file
  // holds (contacts, forces, energies, parameters), .object_model for the model its physics used.
  const LoadedRuns& runs() const { return runs_; }
  const LoadedResults& loadedResults(size_t mode_index) const { return runs_[mode_index].full; }
  // The hand a loaded run tracked with (its results file's hand_model, a calibrated hand say), else
  // the sequence's (handModel()); null where neither exists.
  const HandModel* runHandModel(size_t mode_index) const;
  // runHandModel of the inspected run, else the sequence's hand.
  const HandModel* inspectedHandModel() const;
  // Writes a mode's results to `path` (atomically), naming the object model its physics used. A run
  // made here (Apply to the sequence, a live capture) has its model in memory only: it is written
  // beside the results as STEM.object.ply, as `hoi run` does. Throws InputError naming the file.
  void saveResults(size_t mode_index, const std::filesystem::path& path) const;
  // The frame of results `mode_index`, null when that run does not cover it.
  const ResultFrameSummary* resultFrame(size_t mode_index, int index) const;
  const FrameResult* fullResultFrame(size_t mode_index, int index) const;
  // The mode whose physics the 3D view shows (-1: none loaded).
  int inspectedMode() const { return runs_.inspected(); }
  void setInspectedMode(int mode_index);
  // Centre of mass of the object mesh in its own frame (Eq. 4, hollow), when a mesh is loaded.
  const Eigen::Vector3d& objectCentreOfMass() const { return truth_.object_centre_of_mass; }
  // The object model the physics of the inspected mode uses: the run's own (the tracker's fused
  // surface, saved beside its results), else the sequence's (null without one).
  const ObjectShape* physicsObject() const;
  // The object surface to draw with the inspected mode's results: its own model (the fused surface)
  // when it has one, else the sequence's mesh.
  const TriangleMesh& shownObjectMesh() const;
  // object.nonrigid: how the 3D view draws the object of the inspected run's frame `r`: the
  // frame's deformation graph (null for a rigid frame) and the surface it warps, the run's canonical
  // model (null where the run has none: shownObjectMesh() is drawn as it is).
  struct ShownDeformation {
    std::shared_ptr<const DeformationGraph> graph;
    std::shared_ptr<const TriangleMesh> canonical_surface;
  };
  ShownDeformation shownDeformation(const FrameResult& r) const;

  // The parameters (one registry, the paper's defaults): the tuning panel edits them; each change
  // re-solves the current frame of the inspected mode (tunedFrame), keeping the result shown before
  // as a ghost (tunedGhost). setParameter throws InputError for an unknown name or a bad value.
  ParameterRegistry& parameters() { return tuning_.parameters(); }
  const PipelineOptions& options() const { return tuning_.options(); }
  void setParameter(const std::string& name, double value);
  void resetParameters();
  void loadParameters(const QString& path);        // throws InputError
  void saveParameters(const QString& path) const;  // atomic; throws InputError
  // Re-solving needs the hand, the object model (generated sequences) and loaded results.
  bool canResolve() const;
  QString resolveUnavailableReason() const;
  void resolveCurrentFrame();
  const FrameResult* tunedFrame() const;
  const FrameResult* tunedGhost() const;
  // Runs the inspected mode over the whole sequence with the current parameters in the background,
  // with the kinematics of its results (the depth tracker or perturbed-gt); the result replaces that
  // mode's results. Progress and cancel. A cancelled run keeps where it stopped: while the
  // parameters and the inspected mode stay as they were, resumeApplyToSequence continues it (the
  // frames an uninterrupted run gives, as `hoi run --resume`); starting afresh or opening another
  // sequence forgets it.
  bool startApplyToSequence();
  void cancelApplyToSequence();
  bool canResumeApply() const;
  int pausedApplyFrames() const { return paused_apply_ ? static_cast<int>(paused_apply_->checkpoint.frames.size()) : 0; }
  bool resumeApplyToSequence();
  bool isApplying() const { return apply_.running(); }
  // Adds results computed in memory (replacing those of the same mode), with the object model the
  // run used when it is not the sequence's.
  void setResults(LoadedResults results, std::shared_ptr<const ObjectShape> object_model = nullptr,
                  std::shared_ptr<const TriangleMesh> canonical_surface = nullptr);

  // Capture: the stream of a live device or an .oni file, frame after frame. nextStreamFrame() reads,
  // preprocesses and shows the next frame, writing it to the recording when one is on; it returns
  // false at the end of the stream or when the device fails (errorOccurred says why; the recording
  // is finished so that what was recorded stays readable). streamFps() is the measured rate.
  bool nextStreamFrame();
  double streamFps() const { return capture_.fps(); }
  int streamedFrames() const { return capture_.streamedFrames(); }
  // Stage I and the physics on the stream (paper Sec. 4, frame after frame): the depth tracker starts
  // from the tracker start pose (the ground truth's first frame where the source has one, else placed
  // by the user with placeTrackerStart) and each streamed frame adds a FrameResult to the results of
  // `mode` (kinematics "tracker (live)"), so every view, plot and the inspector show it; the fused
  // model is that mode's object model. A tracker error stops the tracking with a message.
  bool hasTrackerStart() const { return capture_.hasTrackerStart(); }
  void setTrackerStart(const HandPose& theta, const Eigen::Isometry3d& object_pose);
  // The user's placement on the current depth frame: the rest hand with its palm at hand_pixel and
  // the object's frame at object_pixel (identity rotation), each a little behind the seen surface.
  // Throws InputError when a pixel has no depth.
  void placeTrackerStart(const Eigen::Vector2d& hand_pixel, const Eigen::Vector2d& object_pixel);
  void startLiveTracking(RefinementMode mode);  // throws InputError without a start pose
  // A known object model (PLY or OBJ mesh, metres, the object's canonical frame) for the live
  // tracker instead of fusing one (loadKnownObjectModel at the TSDF voxel); an empty path goes back
  // to fusion. Takes effect at the next startLiveTracking. Throws InputError naming the file.
  void setKnownObjectModel(const std::string& path);
  const std::string& knownObjectModelPath() const { return capture_.knownObjectModelPath(); }
  void stopLiveTracking();
  bool isLiveTracking() const { return capture_.pipeline() != nullptr; }
  // The object model counts as complete from now on (the physics may start).
  void forceObjectComplete();
  const KinematicEstimate* lastLiveEstimate() const {
    return capture_.pipeline() ? &capture_.pipeline()->lastEstimate() : nullptr;
  }

  // Records the incoming frames to a new sequence folder (InputError when it cannot be created).
  void startRecording(const QString& folder);
  // Finishes sequence.json; returns the number of frames written.
  int stopRecording();
  bool isRecording() const { return capture_.recording(); }

  // Fingertip labels (annotations/README.md) on the colour images, as SequenceLabels keeps them: a
  // folder's fingertip_labels.json, autosaved; a bad file is never overwritten (labelsWarning()).
  bool canLabel() const { return hasSequence() && info().hasColor(); }
  const LabelEditor& labels() const { return labels_.editor(); }
  // Runs one edit on the labels, then emits labelsChanged; an InputError from the edit or a failed
  // autosave is reported through errorOccurred. Returns false when the edit was refused.
  template <class Edit>
  bool editLabels(Edit&& edit) {
    try {
      edit(labels_.editor());
    } catch (const InputError& e) {
      emit errorOccurred(QString::fromStdString(e.what()));
      return false;
    }
    afterLabelEdit();
    return true;
  }
  // Loads another label file for this sequence (throws InputError; nothing changes then).
  void openLabels(const QString& path);
  // Saves the labels to `path` (atomically) and autosaves there from now on.
  void saveLabelsAs(const QString& path);
  QString labelsPath() const;
  QString labelsWarning() const { return QString::fromStdString(labels_.warning()); }

 signals:
  void sequenceOpened();
  void currentFrameChanged(int index);
  void errorOccurred(const QString& message);
  void labelsChanged();
  void resultsChanged();
  void parametersChanged();
  void tunedResultChanged();
  void applyProgress(int done, int total);
  void applyFinished(bool completed);

 private:
  void loadGroundTruth();
  void trackStreamFrame(const Frame& frame);
  void loadDefaultLabels();
  void afterLabelEdit();

  std::unique_ptr<FrameSource> source_;
  QString spec_;
  int current_index_ = -1;
  std::shared_ptr<const PreparedFrame> current_;
  const PreparedFrame no_frame_;
  DepthPreprocessor preprocessor_;  // frames prepared on this thread (streams, prefetch misses)
  std::unique_ptr<FramePrefetcher> prefetcher_;
  SequenceTruth truth_;  // ground_truth.json and its models
  LoadedRuns runs_;
  // The graph shownDeformation built last, and the frame's snapshot it came from.
  mutable std::shared_ptr<const DeformationSnapshot> shown_snapshot_;
  mutable std::shared_ptr<const DeformationGraph> shown_graph_;
  SequenceLabels labels_;  // the fingertip labels and their autosave
  Tuning tuning_;
  // Apply to the sequence.
  BackgroundRun apply_;
  std::string apply_mode_, apply_kinematics_;
  QTimer* apply_timer_ = nullptr;
  struct PausedApply {  // a cancelled Apply to the sequence
    RunCheckpoint checkpoint;
    std::optional<HandModel> hand;
    std::string parameters_json, mode, kinematics;
  };
  std::optional<PausedApply> paused_apply_;
  bool startApply(const RunCheckpoint* resume, std::optional<HandModel> hand);
  void finishApply();
  LiveCapture capture_;
  size_t live_results_index_ = 0;  // the run the live frames go to
  SequenceInfo no_sequence_info_;  // what info() returns while nothing is open
};

}  // namespace hoi
