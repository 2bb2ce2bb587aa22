// Stage 1, searching (Table 4): look-then-move. The head sweeps pan (yaw) at each
// tilt of a list; after a full sweep the body turns by a step; a sighting in
// either head camera stops the scan and the head centres the mark (look), which
// brings it into both cameras; the stage ends when both see it on
// `confirm_frames` consecutive fresh frames.
#include <cmath>

#include "stages.h"

namespace vgrasp::stages {

void SearchStage::Prepare(StageContext& ctx) { detector_ = &ctx.Detector(o_.detector); }

void SearchStage::Enter(StageContext& ctx) {
  detector_ = &ctx.Detector(o_.detector);  // made in Prepare, cached by the context
  mode_ = Mode::kScan;
  tilt_index_ = 0;
  direction_ = 1;
  confirmed_ = 0;
  reached_min_ = false;
  last_seen_s_ = -1;
  unmatched_pairs_ = 0;
  rejected_world_.clear();
  left_ = right_ = Sighting();
}

namespace {
// Unit ray of a blob in world (for remembering rejected red things).
Eigen::Vector3d RayInWorld(const StageContext& ctx, const std::string& cam, const Blob& b) {
  return ctx.frames().Get("world", cam).linear() * ctx.model().camera(cam)->Unproject(b.centroid).normalized();
}
}  // namespace

StageOutput SearchStage::Step(StageContext& ctx, const Observation& obs) {
  StageOutput out;
  Look(ctx, obs, "head_left", *detector_, o_.min_area_px, &left_);
  Look(ctx, obs, "head_right", *detector_, o_.min_area_px, &right_);
  const double t = ctx.time_s();
  // Drop blobs in the direction of red things already found not to be the mark.
  auto drop_rejected = [&](Sighting& s, const std::string& cam) {
    if (!s.updated || rejected_world_.empty() || !ctx.frames().Has(cam)) return;
    std::vector<Blob> keep;
    for (const auto& b : s.blobs) {
      const Eigen::Vector3d r = RayInWorld(ctx, cam, b);
      bool rejected = false;
      for (const auto& d : rejected_world_) rejected |= std::acos(std::clamp(r.dot(d), -1.0, 1.0)) < o_.reject_cone_rad;
      if (!rejected) keep.push_back(b);
    }
    s.blobs = keep;
    s.blob.reset();
    if (!keep.empty()) s.blob = keep.front();
  };
  drop_rejected(left_, "head_left");
  drop_rejected(right_, "head_right");
  const bool fresh = left_.updated || right_.updated;
  if (fresh && (left_.blob || right_.blob)) last_seen_s_ = t;
  if (left_.updated && right_.updated) {
    const auto mark = MatchStereoBlobs(ctx, left_, right_, ctx.target().mark_area_mm2());
    confirmed_ = mark ? confirmed_ + 1 : 0;
    if (mark) ctx.errors().Set("mark_area_mm2", mark->area_mm2);
    if (!mark && left_.blob && right_.blob) {
      // Seen by both but not mark-like: after a few pairs, ignore it and scan on.
      if (++unmatched_pairs_ >= o_.reject_after_pairs) {
        rejected_world_.push_back(RayInWorld(ctx, "head_left", *left_.blob));
        unmatched_pairs_ = 0;
        last_seen_s_ = -1;
        mode_ = Mode::kScan;
      }
    } else {
      unmatched_pairs_ = 0;
    }
  }

  if (confirmed_ >= o_.confirm_frames) {
    out.status = {StageState::kDone, 0, "red mark found in both head cameras"};
    ctx.blackboard().search_found_s = t;
    return out;
  }

  const bool seen_recently = last_seen_s_ >= 0 && t - last_seen_s_ <= o_.lost_after_s;
  if (seen_recently) mode_ = Mode::kCenter;
  else if (mode_ == Mode::kCenter) mode_ = Mode::kScan;

  const Eigen::Vector2d q = obs.neck_q;
  const double neck_gain = o_.neck_gain, neck_max = o_.neck_max_rate_rad_s;
  const std::vector<double>& tilts = o_.scan_tilts_rad;
  const double yaw_max = o_.scan_yaw_max_rad;
  switch (mode_) {
    case Mode::kCenter: {
      // Look: centre the mark using its ray at an assumed depth (only the direction matters).
      const std::string cam = left_.blob ? "head_left" : "head_right";
      const Sighting& s = left_.blob ? left_ : right_;
      if (s.blob && ctx.frames().Has(cam)) {
        const Eigen::Vector3d ray = ctx.model().camera(cam)->Unproject(s.blob->centroid);
        const Eigen::Vector3d p_base =
            ctx.frames().T_base(cam) * (ray.normalized() * o_.assumed_depth_mm);
        out.intent.neck_q_dot = NeckTrack(ctx.model(), q, p_base, neck_gain, neck_max);
      }
      ctx.errors().Set("mode", "center");
      break;
    }
    case Mode::kScan: {
      const double tilt = tilts.empty() ? 0.0 : tilts[tilt_index_ % tilts.size()];
      const double rate = o_.scan_rate_rad_s;
      out.intent.neck_q_dot.y() = std::clamp(neck_gain * (tilt - q.y()), -neck_max, neck_max);
      out.intent.neck_q_dot.x() = direction_ * rate;
      if (direction_ > 0 && q.x() >= yaw_max) {
        direction_ = -1;
        if (reached_min_) {  // a full sweep at this tilt
          reached_min_ = false;
          if (++tilt_index_ % std::max<size_t>(1, tilts.size()) == 0) {
            mode_ = Mode::kTurn;
            turn_until_s_ = t + o_.turn_step_rad / o_.turn_rate_rad_s;
          }
        }
      } else if (direction_ < 0 && q.x() <= -yaw_max) {
        direction_ = 1;
        reached_min_ = true;
      }
      ctx.errors().Set("mode", "scan");
      break;
    }
    case Mode::kTurn: {
      // Move: turn the body with the head looking straight ahead.
      out.intent.base_velocity.z() = o_.turn_rate_rad_s;
      out.intent.neck_q_dot = (neck_gain * (Eigen::Vector2d(0, tilts.empty() ? 0.0 : tilts[0]) - q));
      out.intent.neck_q_dot = SaturateNorm(out.intent.neck_q_dot, neck_max);
      if (t >= turn_until_s_) {
        mode_ = Mode::kScan;
        direction_ = 1;
        reached_min_ = false;
      }
      ctx.errors().Set("mode", "turn");
      break;
    }
  }
  ctx.errors().Set("confirmed_frames", confirmed_);
  out.status.error_norm = left_.blob || right_.blob ? 0.5 : 1.0;
  return out;
}

}  // namespace vgrasp::stages
