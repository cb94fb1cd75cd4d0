#include "parse.h"

#include <stdexcept>

namespace camsync::bindings {

const SolverInfo &parse_solver(const std::string &name) {
    try {
        return find_solver(name);
    } catch (const std::invalid_argument &error) {
        throw nb::value_error(error.what());
    }
}

ErrorMetric parse_error(const std::string &name, Geometry geometry) {
    if (geometry == Geometry::kHomography) {
        if (name != "transfer")
            throw nb::value_error(("a homography uses the symmetric transfer error, got '" + name + "'").c_str());
        return ErrorMetric::kSymmetricTransfer;
    }
    if (name == "sampson") return ErrorMetric::kSampson;
    if (name == "symmetric_epipolar") return ErrorMetric::kSymmetricEpipolar;
    throw nb::value_error(("error must be 'sampson' or 'symmetric_epipolar' for F, got '" + name + "'").c_str());
}

Geometry parse_geometry(const std::string &model) {
    return parse_choice<Geometry>(model, "model", {{"F", Geometry::kFundamental}, {"H", Geometry::kHomography}});
}

Matrix3 to_matrix3(const InputArray &array) {
    if (array.ndim() != 2 || array.shape(0) != 3 || array.shape(1) != 3) throw nb::value_error("matrix must have shape (3, 3)");
    Matrix3 M;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) M(r, c) = array.data()[3 * r + c];
    if (!M.allFinite()) throw nb::value_error("matrix must be finite");
    return M;
}

}  // namespace camsync::bindings
