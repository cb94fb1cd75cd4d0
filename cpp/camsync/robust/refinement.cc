#include "camsync/robust/refinement.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "camsync/robust/errors.h"

namespace camsync {
namespace {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;

Matrix3 cross_matrix(int axis) {
    Matrix3 K = Matrix3::Zero();
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    K(b, a) = 1.0;
    K(a, b) = -1.0;
    return K;
}

Matrix3 rotation(const Eigen::Vector3d &w) {
    const double angle = w.norm();
    return angle > 0.0 ? Matrix3(Eigen::AngleAxisd(angle, w / angle)) : Matrix3::Identity();
}

Eigen::Matrix<double, 9, 1> entries(const Matrix3 &M) {
    Eigen::Matrix<double, 9, 1> e;
    for (int k = 0; k < 9; ++k) e(k) = M(k / 3, k % 3);
    return e;
}

// F = U diag(1, s, 0) V^T with U, V rotations (the third columns, which F does not see, fix the
// determinants).
class RankTwoFundamental {
   public:
    static constexpr int kParams = 7, kResiduals = 1;
    explicit RankTwoFundamental(const Matrix3 &F) {
        const Eigen::JacobiSVD<Matrix3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
        U_ = svd.matrixU();
        V_ = svd.matrixV();
        if (U_.determinant() < 0) U_.col(2) *= -1.0;
        if (V_.determinant() < 0) V_.col(2) *= -1.0;
        const Eigen::Vector3d sv = svd.singularValues();
        s_ = sv(0) > 0.0 ? sv(1) / sv(0) : 0.0;
        update();
    }
    const Matrix3 &matrix() const { return F_; }
    // dF/d(w_U, w_V, s) at the current point, F's entries row-major.
    Eigen::Matrix<double, 9, kParams> jacobian() const {
        Eigen::Matrix<double, 9, kParams> J;
        const Matrix3 S = Eigen::Vector3d(1.0, s_, 0.0).asDiagonal();
        for (int k = 0; k < 3; ++k) {
            J.col(k) = entries(U_ * cross_matrix(k) * S * V_.transpose());
            J.col(3 + k) = entries(-U_ * S * cross_matrix(k) * V_.transpose());
        }
        J.col(6) = entries(U_.col(1) * V_.col(1).transpose());
        return J;
    }
    RankTwoFundamental retract(const Vector &step) const {
        RankTwoFundamental next = *this;
        next.U_ = U_ * rotation(step.segment<3>(0));
        next.V_ = V_ * rotation(step.segment<3>(3));
        next.s_ = s_ + step(6);
        next.update();
        return next;
    }
    ResidualJacobian<kResiduals> residual(const Eigen::Vector2d &x1, const Eigen::Vector2d &y) const {
        return sampson_residual(F_, x1, y);
    }

   private:
    void update() { F_ = U_ * Eigen::Vector3d(1.0, s_, 0.0).asDiagonal() * V_.transpose(); }
    Matrix3 U_, V_, F_;
    double s_ = 0.0;
};

// H (I + D), D_33 = 0, renormalised after every step.
class Homography {
   public:
    static constexpr int kParams = 8, kResiduals = 4;
    explicit Homography(const Matrix3 &H) : H_(H / H.norm()) { update(); }
    const Matrix3 &matrix() const { return H_; }
    Eigen::Matrix<double, 9, kParams> jacobian() const {
        Eigen::Matrix<double, 9, kParams> J;
        for (int k = 0; k < kParams; ++k) {  // dH/dD_ij = H e_i e_j^T
            Matrix3 E = Matrix3::Zero();
            E.col(k % 3) = H_.col(k / 3);
            J.col(k) = entries(E);
        }
        return J;
    }
    Homography retract(const Vector &step) const {
        Matrix3 D = Matrix3::Zero();
        for (int k = 0; k < kParams; ++k) D(k / 3, k % 3) = step(k);
        return Homography(H_ * (Matrix3::Identity() + D));
    }
    ResidualJacobian<kResiduals> residual(const Eigen::Vector2d &x1, const Eigen::Vector2d &y) const {
        return transfer_residuals(H_, H_inverse_, x1, y);
    }
    bool valid() const { return invertible_; }

   private:
    void update() {
        const Eigen::FullPivLU<Matrix3> lu(H_);
        invertible_ = lu.isInvertible();
        H_inverse_ = invertible_ ? Matrix3(lu.inverse()) : Matrix3::Zero();
    }
    Matrix3 H_, H_inverse_;
    bool invertible_ = true;
};

template <class Model>
bool usable(const Model &model) {
    if constexpr (std::is_same_v<Model, Homography>) return model.valid() && model.matrix().allFinite();
    return model.matrix().allFinite();
}

struct Loss {
    double scale;
    double cost(double r) const {
        if (scale <= 0.0) return r * r;
        const double z = r / scale;
        return 2.0 * scale * scale * (std::sqrt(1.0 + z * z) - 1.0);
    }
    double weight(double r) const {  // IRLS weight: d cost / d(r^2)
        if (scale <= 0.0) return 1.0;
        const double z = r / scale;
        return 1.0 / std::sqrt(1.0 + z * z);
    }
    double curvature(double r) const {  // (d^2 cost / dr^2) / 2: the Gauss-Newton weight of the covariance
        if (scale <= 0.0) return 1.0;
        const double z = r / scale, s = 1.0 + z * z;
        return 1.0 / (s * std::sqrt(s));
    }
};

// The time parameters (beta, rho_step) follow the model's in the parameter vector.
template <class Model>
class Problem {
   public:
    Problem(const Correspondences &data, const std::vector<int> &rows, const std::vector<double> &t,
            const RefinementOptions &options)
        : data_(data), rows_(rows), t_(t), loss_{options.loss_scale} {
        beta_index_ = options.refine_beta ? Model::kParams : -1;
        rho_index_ = options.refine_rho ? Model::kParams + (options.refine_beta ? 1 : 0) : -1;
        params_ = Model::kParams + (beta_index_ >= 0) + (rho_index_ >= 0);
    }
    int beta_index() const { return beta_index_; }
    int rate_index() const { return rho_index_; }

    // The robust cost; with normal != nullptr also J^T W J and J^T W r, W the IRLS weights (or,
    // for the covariance, the loss's curvature).
    double evaluate(const Model &model, double beta, double rho_step, Matrix *normal, Vector *gradient,
                    std::vector<double> *residuals = nullptr, bool curvature = false) const {
        if (!usable(model)) return std::numeric_limits<double>::infinity();
        Eigen::Matrix<double, 9, Model::kParams> dM;
        if (normal) {
            dM = model.jacobian();
            normal->setZero(params_, params_);
            gradient->setZero(params_);
        }
        if (residuals) residuals->clear();
        Eigen::Matrix<double, Model::kResiduals, Eigen::Dynamic> J(Model::kResiduals, params_);
        double cost = 0.0;
        const size_t n = rows_.empty() ? data_.x1.size() : rows_.size();
        for (size_t k = 0; k < n; ++k) {
            const size_t i = rows_.empty() ? k : static_cast<size_t>(rows_[k]);
            const double t = t_.empty() ? 0.0 : t_[i];
            const Eigen::Vector2d y = data_.u[i] + (beta + rho_step * t) * data_.v[i];
            const ResidualJacobian<Model::kResiduals> e = model.residual(data_.x1[i], y);
            for (int c = 0; c < Model::kResiduals; ++c) cost += loss_.cost(e.r(c));
            if (residuals)
                for (int c = 0; c < Model::kResiduals; ++c) residuals->push_back(e.r(c));
            if (!normal) continue;
            J.leftCols(Model::kParams) = e.d_matrix * dM;
            const Eigen::Matrix<double, Model::kResiduals, 1> along = e.d_point * data_.v[i];
            if (beta_index_ >= 0) J.col(beta_index_) = along;
            if (rho_index_ >= 0) J.col(rho_index_) = along * t;
            Eigen::Matrix<double, Model::kResiduals, 1> w;
            for (int c = 0; c < Model::kResiduals; ++c) w(c) = loss_.weight(e.r(c));
            gradient->noalias() += J.transpose() * w.cwiseProduct(e.r);
            if (curvature)
                for (int c = 0; c < Model::kResiduals; ++c) w(c) = loss_.curvature(e.r(c));
            normal->noalias() += J.transpose() * w.asDiagonal() * J;
        }
        return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
    }

   private:
    const Correspondences &data_;
    const std::vector<int> &rows_;
    const std::vector<double> &t_;
    Loss loss_;
    int beta_index_ = -1, rho_index_ = -1, params_ = 0;
};

// The time parameters' block of the normal matrix's pseudo-inverse. The matrix is equilibrated
// first (unit diagonal): its parameters differ in scale by many orders (a rho_step multiplies frame
// offsets in the thousands), and a tolerance on the raw eigenvalues would drop well-determined
// directions along with the truly undetermined ones.
Eigen::Matrix2d time_block_of_inverse(const Matrix &normal, int beta_index, int rate_index) {
    const Vector d = normal.diagonal().cwiseMax(0.0).cwiseSqrt().cwiseInverse().unaryExpr(
        [](double x) { return std::isfinite(x) ? x : 0.0; });
    const Matrix scaled = d.asDiagonal() * normal * d.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Matrix> eigen(scaled);
    const Vector values = eigen.eigenvalues();
    const double tolerance = values.cwiseAbs().maxCoeff() * 1e-12 * static_cast<double>(normal.rows());
    Vector inverse_values = values;
    for (Eigen::Index k = 0; k < values.size(); ++k) inverse_values(k) = values(k) > tolerance ? 1.0 / values(k) : 0.0;
    const Matrix inverse = d.asDiagonal() * eigen.eigenvectors() * inverse_values.asDiagonal() *
                           eigen.eigenvectors().transpose() * d.asDiagonal();
    Eigen::Matrix2d block = Eigen::Matrix2d::Zero();
    const int index[2] = {beta_index, rate_index};
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
            if (index[a] >= 0 && index[b] >= 0) block(a, b) = inverse(index[a], index[b]);
    return block;
}

// Damping raised tenfold per rejected step, up to 1e-3 * 10^20: in a narrow valley (a model that
// nearly absorbs a time shift) only a tiny step along the gradient lowers the cost, and giving up
// earlier stalls the refinement far from the minimum.
constexpr int kDampingAttempts = 20;

template <class Model>
RefinementReport refine(const Problem<Model> &problem, int max_iterations, TimedModel *timed) {
    Model model(timed->matrix);
    double beta = timed->beta, rho_step = 0.0;
    RefinementReport report;
    Matrix normal;
    Vector gradient;
    double cost = problem.evaluate(model, beta, rho_step, &normal, &gradient);
    report.initial_cost = cost;
    double lambda = 1e-3;
    const int b = problem.beta_index(), r = problem.rate_index();
    for (; report.iterations < max_iterations && std::isfinite(cost); ++report.iterations) {
        bool improved = false;
        for (int attempt = 0; attempt < kDampingAttempts && !improved; ++attempt) {
            Matrix damped = normal;
            damped.diagonal() += lambda * (normal.diagonal().array() + 1e-12).matrix();
            const Vector step = damped.ldlt().solve(-gradient);
            if (!step.allFinite()) break;
            const Model next = model.retract(step.head(Model::kParams));
            const double next_beta = beta + (b >= 0 ? step(b) : 0.0), next_rho_step = rho_step + (r >= 0 ? step(r) : 0.0);
            const double next_cost = problem.evaluate(next, next_beta, next_rho_step, nullptr, nullptr);
            if (next_cost < cost) {
                report.converged = cost - next_cost <= 1e-10 * cost;
                model = next;
                beta = next_beta;
                rho_step = next_rho_step;
                cost = next_cost;
                improved = true;
                lambda = std::max(lambda / 10.0, 1e-12);
            } else {
                lambda *= 10.0;
            }
        }
        if (!improved) report.converged = true;  // no step lowers the cost: a minimum to the damping's eye
        if (!improved || report.converged) break;
        problem.evaluate(model, beta, rho_step, &normal, &gradient);
    }
    report.cost = problem.evaluate(model, beta, rho_step, &normal, &gradient, &report.residuals, true);
    if (std::isfinite(report.cost) && report.cost <= report.initial_cost) {
        timed->matrix = model.matrix() / model.matrix().norm();
        timed->beta = beta;
        report.rho_step = rho_step;
    }
    report.time_information_inverse = time_block_of_inverse(normal, b, r);
    return report;
}

}  // namespace

RefinementReport refine_timed_model(const Correspondences &data, const std::vector<int> &rows,
                                    const std::vector<double> &time_offsets, Geometry geometry,
                                    const RefinementOptions &options, TimedModel *model) {
    if (geometry == Geometry::kHomography)
        return refine(Problem<Homography>(data, rows, time_offsets, options), options.max_iterations, model);
    return refine(Problem<RankTwoFundamental>(data, rows, time_offsets, options), options.max_iterations, model);
}

std::vector<int> refinement_subset(const std::vector<int> &inliers, int max_points) {
    if (static_cast<int>(inliers.size()) <= max_points) return inliers;
    std::vector<int> subset;
    const double step = static_cast<double>(inliers.size()) / max_points;
    for (int k = 0; k < max_points; ++k) subset.push_back(inliers[static_cast<size_t>(k * step)]);
    return subset;
}

}  // namespace camsync
