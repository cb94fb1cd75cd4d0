// The camera + time-shift estimator for the generic RANSAC (robust/ransac.h): image samples of a
// moving object against its 3D trajectory, linearised at the current time mapping.
#pragma once

#include <vector>

#include "camsync/robust/types.h"
#include "camsync/solvers/p_beta_6pt.h"

namespace camsync {

// For each image sample x_i: the trajectory's point X_i at the sample's linearisation time and
// its velocity V_i there, per unit of the trajectory's time.
struct TrajectoryCorrespondences {
    Points2D x;
    Points3D X, V;
};

// A projection matrix (unit Frobenius norm, det of its left 3x3 positive, so that points in
// front of the camera have a positive third coordinate) and the correction of the time shift in
// the trajectory's time units.
struct TimedCamera {
    CameraMatrix P = CameraMatrix::Zero();
    double shift = 0.0;
};

// The squared reprojection error of x against P [X + shift V; 1], infinite behind the camera.
double squared_reprojection_error(const TimedCamera &camera, const Eigen::Vector2d &x, const Eigen::Vector3d &X,
                                  const Eigen::Vector3d &V);

// Models from p_beta_6pt, scored by the reprojection error (MSAC; the pretest points first, no
// further where their inlier share is below half the best model's; bail out above the best cost); refine: the DLT on the inliers at the model's shift, then Gauss-Newton
// steps of the shift alone, kept where the inliers' error falls.
class TimedCameraEstimator {
   public:
    using Model = TimedCamera;
    TimedCameraEstimator(const TrajectoryCorrespondences &data, const RansacOptions &options)
        : data_(data), options_(options) {}
    int sample_size() const { return 6; }
    size_t num_data() const { return data_.x.size(); }
    void score_first(const std::vector<int> &subset);
    void generate(const std::vector<int> &sample, std::vector<TimedCamera> *models);
    double score(const TimedCamera &model, double squared_threshold, double bail_out, int best_inliers,
                 int *inliers) const;
    void inliers(const TimedCamera &model, double squared_threshold, std::vector<char> *mask) const;
    void refine(const std::vector<int> &inliers, TimedCamera *model) const;

   private:
    const TrajectoryCorrespondences &data_;
    RansacOptions options_;
    std::vector<int> order_;  // the pretest points, then the others
    Points2D x_;
    Points3D X_, V_;
    std::vector<CameraMatrix> cameras_;
    std::vector<double> shifts_;
};

// One RANSAC of p_beta_6pt on the correspondences.
RansacStats estimate_timed_camera(const TrajectoryCorrespondences &data, const RansacOptions &options,
                                  TimedCamera *model, std::vector<char> *inlier_mask);

}  // namespace camsync
