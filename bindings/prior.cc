// Bindings of the shift prior's batched eigenvalues (camsync.prior).
#include "camsync/util/symmetric_eigen.h"
#include "convert.h"

namespace camsync::bindings {

void bind_prior(nb::module_ &m) {
    m.def(
        "smallest_eigenvalues",
        [](const InputArray &matrices) {
            if (matrices.ndim() != 3 || matrices.shape(1) != 9 || matrices.shape(2) != 9)
                throw nb::value_error("matrices must have shape (n, 9, 9)");
            const size_t n = matrices.shape(0);
            const size_t shape[2] = {n, 2};
            auto [out, out_data] = new_array<double>(shape);
            {
                nb::gil_scoped_release release;
                smallest_eigenvalues_9x9(matrices.data(), n, out_data);
            }
            return out;
        },
        nb::arg("matrices"),
        "The two smallest eigenvalues, ascending, of each symmetric 9x9 matrix of an (n, 9, 9) array: (n, 2).");
}

}  // namespace camsync::bindings
