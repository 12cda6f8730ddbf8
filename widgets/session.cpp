#include "widgets/session.h"

#include <algorithm>

#include "io/error.h"
#include "io/open_frame_source.h"
#include "io/sequence_folder.h"

namespace hoi {

Session::Session(QObject* parent) : QObject(parent) {}
Session::~Session() = default;

void Session::openSequence(const QString& spec) {
  auto source = openFrameSource(spec.toStdString());  // throws InputError; state unchanged
  source_ = std::move(source);
  spec_ = spec;
  loadGroundTruth();
  current_index_ = -1;
  current_frame_ = Frame();
  emit sequenceOpened();
  setCurrentFrame(0);
}

void Session::loadGroundTruth() {
  ground_truth_.reset();
  hand_model_.reset();
  object_mesh_ = TriangleMesh();
  ground_truth_warning_.clear();
  const auto* folder = dynamic_cast<const SequenceFolderSource*>(source_.get());
  if (!folder) return;
  const std::filesystem::path gt_path = folder->folder() / "ground_truth.json";
  if (!std::filesystem::exists(gt_path)) return;
  try {
    ground_truth_ = readGroundTruth(gt_path);
    if (!ground_truth_->hand_model_file.empty() && std::filesystem::exists(folder->folder() / ground_truth_->hand_model_file))
      hand_model_ = HandModel::load(folder->folder() / ground_truth_->hand_model_file);
    if (!ground_truth_->object_mesh_file.empty() && std::filesystem::exists(folder->folder() / ground_truth_->object_mesh_file))
      object_mesh_ = loadTriangleMesh(folder->folder() / ground_truth_->object_mesh_file);
  } catch (const InputError& e) {
    ground_truth_.reset();
    hand_model_.reset();
    object_mesh_ = TriangleMesh();
    ground_truth_warning_ = QString::fromStdString(e.what());
  }
}

const GroundTruthFrame* Session::groundTruthFrame(int index) const {
  if (!ground_truth_) return nullptr;
  const auto& frames = ground_truth_->frames;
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
  try {
    Frame frame = source_->isSeekable() ? source_->read(index) : source_->next().value_or(Frame());
    preprocessor_.process(frame.depth, source_->info().depth_scale_m, source_->info().cameras.depth);
    current_frame_ = std::move(frame);
    current_index_ = index;
  } catch (const InputError& e) {
    emit errorOccurred(QString::fromStdString(e.what()));
    return false;
  }
  emit currentFrameChanged(current_index_);
  return true;
}

}  // namespace hoi
