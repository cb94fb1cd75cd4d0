// Bindings of the shift priors' batched eigenvalues (camsync.prior, camsync.prior3d).
#include "camsync/util/symmetric_eigen.h"
#include "convert.h"

namespace camsync::bindings {

void bind_prior(nb::module_ &m) {
    m.def(
        "smallest_eigenvalues",
        [](const InputArray &matrices) {
            const bool square = matrices.ndim() == 3 && matrices.shape(1) == matrices.shape(2);
            if (!square || (matrices.shape(1) != 9 && matrices.shape(1) != 12))
                throw nb::value_error("matrices must have shape (n, 9, 9) or (n, 12, 12)");
            const size_t n = matrices.shape(0);
            const size_t shape[2] = {n, 2};
            auto [out, out_data] = new_array<double>(shape);
            {
                nb::gil_scoped_release release;
                smallest_eigenvalues(matrices.data(), n, static_cast<int>(matrices.shape(1)), out_data);
            }
            return out;
        },
        nb::arg("matrices"),
        "The two smallest eigenvalues, ascending, of each symmetric matrix of an (n, 9, 9) or (n, 12, 12) "
        "array: (n, 2).");
}

}  // namespace camsync::bindings
