#include "widgets/session.h"

#include <algorithm>

#include "base/error.h"
#include "io/open_frame_source.h"
#include "base/json_io.h"
#include "io/sequence_folder.h"
#include "pipeline/sequence_run.h"
#include "tracking/depth_preprocessing.h"
#include <QTimer>

namespace hoi {

namespace {
constexpr int kPrefetchedFrames = 8;  // prepared ahead of the current frame (the cache keeps 16)
}  // namespace

Session::Session(QObject* parent) : QObject(parent) {}
Session::~Session() = default;

bool Session::nextStreamFrame() {
  if (!source_) return false;
  try {
    std::optional<Frame> frame = source_->next();
    if (!frame) {
      if (capture_.recording()) stopRecording();
      return false;
    }
    if (capture_.recording()) capture_.record(*frame);
    frame->index = capture_.countFrame();
    current_ = std::make_shared<const PreparedFrame>(prepareFrame(std::move(*frame), source_->info(), preprocessor_));
    current_index_ = current_->index;
  } catch (const InputError& e) {
    const int kept = capture_.recording() ? stopRecording() : -1;
    QString message = QString::fromStdString(e.what());
    if (kept >= 0) message += tr("\nThe recording was finished: %1 frames were kept.").arg(kept);
    emit errorOccurred(message);
    return false;
  }
  if (capture_.pipeline()) trackStreamFrame(current_->frame);
  emit currentFrameChanged(current_index_);
  return true;
}

void Session::setTrackerStart(const HandPose& theta, const Eigen::Isometry3d& object_pose) {
  capture_.setTrackerStart(theta, object_pose);
}

void Session::placeTrackerStart(const Eigen::Vector2d& hand_pixel, const Eigen::Vector2d& object_pixel) {
  if (!hasSequence()) throw InputError("tracker placement", "nothing is open", "open a device, an .oni file or a sequence");
  const cv::Mat depth_m = depthToMetres(currentFrame().depth, info().depth_scale_m, preprocessor_.options());
  if (!truth_.hand) truth_.hand = HandModel::makeDefaultRightHand();
  const auto [theta, object_pose] = placedTrackerStart(depth_m, info().cameras.depth, *truth_.hand, hand_pixel, object_pixel);
  setTrackerStart(theta, object_pose);
}

void Session::startLiveTracking(RefinementMode mode) {
  if (!hasSequence()) throw InputError("live tracking", "nothing is open", "open a device, an .oni file or a sequence");
  if (!truth_.hand) truth_.hand = HandModel::makeDefaultRightHand();
  capture_.startTracking(*truth_.hand, info().cameras, info().fps > 0 ? info().fps : 30.0, tuning_.options(), mode);
  LoadedResults live;
  live.sequence = info().name;
  live.mode = refinementModeName(mode);
  live.kinematics = "tracker (live)";
  live.parameters_json = tuning_.parameters().toJson().dump();
  live.friction_mu = tuning_.options().optimizer.friction_mu;
  live.max_candidate_distance_m = tuning_.options().optimizer.max_candidate_distance_m;
  setResults(std::move(live));
  live_results_index_ = *runs_.find(refinementModeName(mode));
}

void Session::stopLiveTracking() { capture_.stopTracking(); }

void Session::setKnownObjectModel(const std::string& path) {
  capture_.setKnownObjectModel(path, tuning_.options().tracker.tsdf.voxelSizeM());
}

void Session::forceObjectComplete() {
  if (TrackingPipeline* live = capture_.pipeline()) live->forceObjectComplete();
  tuning_.parameters().set("tracker.complete_at_frame", std::max(0, current_index_));  // runs from here on complete it too
  emit parametersChanged();
}

void Session::trackStreamFrame(const Frame& frame) {
  try {
    TrackingPipeline& live = *capture_.pipeline();
    FrameResult result = live.process(frame, info().depth_scale_m);
    // Append to the live mode's results; its object model is the tracker's.
    LoadedRun& run = runs_[live_results_index_];
    run.object_model = live.objectModel();
    // object.nonrigid: the surface the frames' deformation warps, copied when the tracker regrew it.
    if (const TriangleMesh& canonical = live.tracker().canonicalSurface();
        live.tracker().deformation() && !canonical.empty() &&
        (!run.canonical_surface || run.canonical_surface->vertices.size() != canonical.vertices.size() ||
         run.canonical_surface->faces.size() != canonical.faces.size()))
      run.canonical_surface = std::make_shared<const TriangleMesh>(canonical);
    run.append(std::move(result));
    emit resultsChanged();
  } catch (const InputError& e) {
    stopLiveTracking();
    emit errorOccurred(tr("Live tracking stopped: %1").arg(QString::fromStdString(e.what())));
  }
}

void Session::startRecording(const QString& folder) {
  if (!source_) throw InputError(folder.toStdString(), "nothing to record", "open a device or an .oni file first");
  capture_.startRecording(folder.toStdString(), source_->info());
}

int Session::stopRecording() {
  std::string error;
  const int written = capture_.stopRecording(&error);
  if (!error.empty()) emit errorOccurred(QString::fromStdString(error));
  return written;
}

void Session::setParameter(const std::string& name, double value) {
  tuning_.set(name, value);  // throws InputError with the range
  emit parametersChanged();
  resolveCurrentFrame();
}

void Session::resetParameters() {
  tuning_.resetToDefaults();
  emit parametersChanged();
  resolveCurrentFrame();
}

void Session::loadParameters(const QString& path) {
  tuning_.load(path.toStdString());  // all of it, or nothing on an InputError
  emit parametersChanged();
  resolveCurrentFrame();
}

void Session::saveParameters(const QString& path) const { tuning_.save(path.toStdString()); }

const HandModel* Session::runHandModel(size_t mode_index) const {
  if (mode_index < runs_.size() && runs_[mode_index].full.hand_model) return &*runs_[mode_index].full.hand_model;
  return truth_.hand ? &*truth_.hand : nullptr;
}

const HandModel* Session::inspectedHandModel() const {
  if (runs_.inspected() >= 0) return runHandModel(static_cast<size_t>(runs_.inspected()));
  return truth_.hand ? &*truth_.hand : nullptr;
}

QString Session::resolveUnavailableReason() const {
  if (!hasSequence()) return tr("open a sequence");
  if (!inspectedHandModel()) return tr("the sequence has no hand model (hand.json) and the results hold none");
  if (!physicsObject()) return tr("the sequence has no object model the physics can use");
  if (runs_.inspected() < 0) return tr("load results (File > Load results) to re-solve their frames");
  return QString();
}

bool Session::canResolve() const { return resolveUnavailableReason().isEmpty(); }

void Session::resolveCurrentFrame() {
  if (!canResolve()) return;
  const LoadedResults& run = runs_.inspectedRun()->full;
  if (!fullResultFrame(static_cast<size_t>(runs_.inspected()), current_index_)) return;
  try {
    const cv::Mat depth_m = depthToMetres(currentFrame().depth, info().depth_scale_m, tuning_.options().preprocess);
    FrameResult solved = resolveFrame(run, current_index_, *inspectedHandModel(), *physicsObject(), tuning_.options(), info().fps,
                                      info().cameras, depth_m);
    tuning_.setResolved(std::move(solved), *fullResultFrame(static_cast<size_t>(runs_.inspected()), current_index_));
  } catch (const InputError& e) {
    emit errorOccurred(QString::fromStdString(e.what()));
    return;
  }
  emit tunedResultChanged();
}

const FrameResult* Session::tunedFrame() const { return tuning_.resolved(current_index_); }

const FrameResult* Session::tunedGhost() const { return tuning_.ghost(current_index_); }

bool Session::startApplyToSequence() {
  const LoadedRun* inspected = runs_.inspectedRun();
  if (apply_.running() || !inspected) return false;
  // The run tracks with the inspected run's own hand where it carries one, as `hoi run --hand`.
  if (!startApply(nullptr, inspected->full.hand_model)) return false;
  paused_apply_.reset();
  return true;
}

bool Session::canResumeApply() const {
  const LoadedRun* inspected = runs_.inspectedRun();
  return paused_apply_ && !apply_.running() && inspected && inspected->full.mode == paused_apply_->mode &&
         tuning_.parameters().toJson().dump() == paused_apply_->parameters_json;
}

bool Session::resumeApplyToSequence() {
  if (!canResumeApply()) return false;
  const PausedApply paused = *paused_apply_;
  return startApply(&paused.checkpoint, paused.hand);
}

bool Session::startApply(const RunCheckpoint* resume, std::optional<HandModel> hand) {
  const auto* folder = dynamic_cast<const SequenceFolderSource*>(source_.get());
  const LoadedRun* inspected = runs_.inspectedRun();
  if (apply_.running() || !folder || !inspected) return false;
  apply_mode_ = inspected->full.mode;
  apply_kinematics_ = inspected->full.kinematics == "tracker" ? "tracker" : "perturbed-gt";
  const bool tracker = apply_kinematics_ == "tracker";
  if (!tracker && !truth_.ground_truth) return false;
  apply_.start(folder->folder(), tuning_.options(), parseRefinementMode(apply_mode_), tracker,
               tracker ? frameCount() : static_cast<int>(truth_.ground_truth->frames.size()), std::move(hand), resume);
  if (!apply_timer_) {
    apply_timer_ = new QTimer(this);
    apply_timer_->setInterval(100);
    connect(apply_timer_, &QTimer::timeout, this, [this] {
      if (apply_.finished()) {
        finishApply();
        return;
      }
      emit applyProgress(apply_.done(), apply_.total());
    });
  }
  apply_timer_->start();
  return true;
}

void Session::cancelApplyToSequence() { apply_.cancel(); }

void Session::finishApply() {
  apply_timer_->stop();
  BackgroundRun::Outcome outcome = apply_.take();
  if (!outcome.error.empty()) emit errorOccurred(QString::fromStdString(outcome.error));
  paused_apply_.reset();
  if (!outcome.completed && outcome.error.empty() && outcome.checkpoint)
    paused_apply_ = PausedApply{std::move(*outcome.checkpoint), outcome.hand, tuning_.parameters().toJson().dump(),
                                apply_mode_, apply_kinematics_};
  if (outcome.completed) {
    LoadedResults results;
    results.sequence = info().name;
    results.mode = apply_mode_;
    results.kinematics = apply_kinematics_;
    results.parameters_json = tuning_.parameters().toJson().dump();
    results.friction_mu = tuning_.options().optimizer.friction_mu;
    results.max_candidate_distance_m = tuning_.options().optimizer.max_candidate_distance_m;
    results.frames = std::move(outcome.frames);
    results.object_model_spacing_m = tuning_.options().tracker.tsdf.voxelSizeM();
    if (apply_kinematics_ == "tracker") results.hand_model = outcome.hand;
    setResults(std::move(results), std::move(outcome.object_model), std::move(outcome.canonical_surface));
  }
  emit applyFinished(outcome.completed);
}

void Session::openSequence(const QString& spec) {
  auto source = openFrameSource(spec.toStdString());  // throws InputError; state unchanged
  if (apply_.running()) {  // a run of the previous sequence: stop it, drop what it made
    apply_.cancel();
    apply_.take();
    apply_timer_->stop();
    emit applyFinished(false);
  }
  paused_apply_.reset();
  tuning_.forgetResolved();
  if (capture_.recording()) stopRecording();
  capture_.reset();
  prefetcher_.reset();
  source_ = std::move(source);
  spec_ = spec;
  if (const auto* folder = dynamic_cast<const SequenceFolderSource*>(source_.get())) {
    try {  // the worker's own reader; without one every frame is prepared here
      prefetcher_ = std::make_unique<FramePrefetcher>(std::make_unique<SequenceFolderSource>(folder->folder()),
                                                      preprocessor_.options());
    } catch (const InputError&) {
    }
  }
  loadGroundTruth();
  runs_.clear();
  loadDefaultLabels();
  current_index_ = -1;
  current_.reset();
  emit sequenceOpened();
  setCurrentFrame(0);
}

void Session::loadGroundTruth() {
  const auto* folder = dynamic_cast<const SequenceFolderSource*>(source_.get());
  truth_ = folder ? loadSequenceTruth(folder->folder()) : SequenceTruth();
  if (truth_.ground_truth && !truth_.ground_truth->frames.empty()) {  // the tracker starts from the truth's first frame
    const GroundTruthFrame& first = truth_.ground_truth->frames.front();
    if (first.has_theta && first.theta.allFinite() && first.object_pose.allFinite())
      capture_.setTrackerStart(first.theta, Eigen::Isometry3d(first.object_pose));
  }
}

void Session::loadDefaultLabels() {
  const auto* folder = dynamic_cast<const SequenceFolderSource*>(source_.get());
  labels_.openDefault(info(), folder ? std::optional<std::filesystem::path>(folder->folder()) : std::nullopt);
}

void Session::openLabels(const QString& path) {
  if (!canLabel()) throw InputError(path.toStdString(), "no sequence with colour images is open");
  labels_.open(path.toStdString(), info());
  emit labelsChanged();
}

void Session::saveLabelsAs(const QString& path) {
  labels_.saveAs(path.toStdString());
  emit labelsChanged();
}

QString Session::labelsPath() const { return QString::fromStdString(labels_.editor().autosavePath().string()); }

void Session::afterLabelEdit() {
  emit labelsChanged();
  if (!labels_.editor().autosaveError().empty())
    emit errorOccurred(QObject::tr("Labels not saved: %1").arg(QString::fromStdString(labels_.editor().autosaveError())));
}

void Session::setInspectedMode(int mode_index) {
  if (runs_.setInspected(mode_index)) emit resultsChanged();
}

const FrameResult* Session::fullResultFrame(size_t mode_index, int index) const {
  return mode_index < runs_.size() ? runs_[mode_index].frame(index) : nullptr;
}

void Session::saveResults(size_t mode_index, const std::filesystem::path& path) const {
  if (mode_index >= runs_.size()) throw InputError("save results", "no results of that mode are loaded");
  const LoadedResults& run = runs_[mode_index].full;
  std::string model_file =
      run.object_model_path.empty() ? std::string() : std::filesystem::absolute(run.object_model_path).string();
  DistanceQuery model_distance = run.object_model_distance;
  const ObjectShape* own = runs_[mode_index].object_model.get();
  if (model_file.empty() && own && !own->mesh().empty()) {
    const std::filesystem::path model = path.parent_path() / (path.stem().string() + ".object.ply");
    saveTriangleMeshPly(own->mesh(), model);
    model_file = model.filename().string();
    model_distance = own->distanceQuery();
  }
  std::string canonical_file = run.object_canonical_model_path.empty()
                                   ? std::string()
                                   : std::filesystem::absolute(run.object_canonical_model_path).string();
  const TriangleMesh* canonical = runs_[mode_index].canonical_surface.get();
  if (canonical_file.empty() && canonical && !canonical->empty()) {
    const std::filesystem::path file = path.parent_path() / (path.stem().string() + ".object.canonical.ply");
    saveTriangleMeshPly(*canonical, file);
    canonical_file = file.filename().string();
  }
  writeResults(path, run.sequence, run.mode, run.kinematics, nlohmann::json::parse(run.parameters_json), run.frames,
               model_file, model_distance, run.hand_model ? &*run.hand_model : nullptr, canonical_file);
}

const ObjectShape* Session::physicsObject() const {
  if (const LoadedRun* run = runs_.inspectedRun(); run && run->object_model) return run->object_model.get();
  return truth_.object.get();
}

Session::ShownDeformation Session::shownDeformation(const FrameResult& r) const {
  ShownDeformation shown;
  if (!r.object_deformation || r.object_deformation->nodes.empty()) return shown;
  if (r.object_deformation != shown_snapshot_) {
    try {
      shown_graph_ = std::make_shared<const DeformationGraph>(*r.object_deformation, "frame " + std::to_string(r.index));
    } catch (const InputError&) {
      shown_graph_.reset();  // a graph that cannot be drawn is not drawn (results_io checked its numbers)
    }
    shown_snapshot_ = r.object_deformation;
  }
  shown.graph = shown_graph_;
  if (const LoadedRun* run = runs_.inspectedRun()) shown.canonical_surface = run->canonical_surface;
  return shown;
}

const TriangleMesh& Session::shownObjectMesh() const {
  const ObjectShape* object = physicsObject();
  return object && object != truth_.object.get() ? object->mesh() : truth_.object_mesh;
}

void Session::loadResults(const QString& path) {
  LoadedResults loaded = readLoadedResults(path.toStdString());
  if (hasSequence() && !loaded.sequence.empty() && !info().name.empty() && loaded.sequence != info().name)
    throw InputError(path.toStdString(), "holds results of sequence \"" + loaded.sequence + "\", not \"" + info().name + "\"",
                     "load the results of this sequence");
  std::shared_ptr<const ObjectShape> object = loadRunObjectModel(loaded);  // throws InputError naming the PLY
  std::shared_ptr<const TriangleMesh> canonical = loadRunCanonicalSurface(loaded);
  setResults(std::move(loaded), std::move(object), std::move(canonical));
}

void Session::setResults(LoadedResults loaded, std::shared_ptr<const ObjectShape> object_model,
                         std::shared_ptr<const TriangleMesh> canonical_surface) {
  tuning_.forgetResolved();
  runs_.set(std::move(loaded), std::move(object_model), std::move(canonical_surface));
  emit resultsChanged();
}

const ResultFrameSummary* Session::resultFrame(size_t mode_index, int index) const {
  return mode_index < runs_.size() ? runs_[mode_index].summaryFrame(index) : nullptr;
}

const GroundTruthFrame* Session::groundTruthFrame(int index) const {
  if (!truth_.ground_truth) return nullptr;
  const auto& frames = truth_.ground_truth->frames;
  // Frames are stored in increasing index order, usually one per frame.
  if (index >= 0 && index < static_cast<int>(frames.size()) && frames[index].index == index) return &frames[index];
  for (const auto& f : frames)
    if (f.index == index) return &f;
  return nullptr;
}

const SequenceInfo& Session::info() const {
  return source_ ? source_->info() : no_sequence_info_;
}

int Session::frameCount() const { return source_ ? std::max(0, source_->info().frame_count) : 0; }

bool Session::setCurrentFrame(int index) {
  if (!source_) return false;
  const int count = frameCount();
  if (count > 0) index = std::clamp(index, 0, count - 1);
  if (index == current_index_) return true;
  std::shared_ptr<const PreparedFrame> prepared = prefetcher_ ? prefetcher_->take(index) : nullptr;
  if (!prepared) {
    if (source_->isSeekable()) {
      prepared = std::make_shared<const PreparedFrame>(prepareFrame(*source_, index, preprocessor_));
    } else {
      try {
        prepared = std::make_shared<const PreparedFrame>(
            prepareFrame(source_->next().value_or(Frame()), source_->info(), preprocessor_));
      } catch (const InputError& e) {
        emit errorOccurred(QString::fromStdString(e.what()));
        return false;
      }
    }
  }
  if (!prepared->error.empty()) {
    emit errorOccurred(QString::fromStdString(prepared->error));
    return false;
  }
  // The next frames in the direction of the step (a jump reads on forwards) while this one is shown.
  const int step = index < current_index_ && current_index_ - index <= 10 ? -1 : 1;
  current_ = std::move(prepared);
  current_index_ = index;
  if (prefetcher_) prefetcher_->prefetch(index + step, step, kPrefetchedFrames);
  emit currentFrameChanged(current_index_);
  return true;
}

}  // namespace hoi
