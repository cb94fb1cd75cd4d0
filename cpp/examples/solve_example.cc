// Using the camsync C++ core without Python: recover F and the time shift from 8 correspondences.
#include <cstdio>

#include "camsync/camsync.h"

int main() {
    // Camera 2 sits 0.5 to the right of camera 1 (focal length 1000 px, same orientation), so a
    // point at depth Z appears 500 / Z px further left; camera 2's samples are 2.5 frames late:
    // the synchronized point is u_i + 2.5 v_i, for velocities v_i in px/frame.
    camsync::Points2D x1, x2, v;
    const double points[8][2] = {{100, 200}, {400, 250}, {700, 300}, {150, 600},
                                 {500, 700}, {800, 650}, {300, 450}, {650, 500}};
    for (int i = 0; i < 8; ++i) {
        const Eigen::Vector2d a(points[i][0], points[i][1]);
        const Eigen::Vector2d velocity(3.0 + i, 8.0 - i);
        x1.push_back(a);
        const double depth = 4.0 + 0.7 * i;
        x2.push_back(Eigen::Vector2d(a.x() - 500.0 / depth, a.y()) - 2.5 * velocity);
        v.push_back(velocity);
    }
    std::vector<camsync::Matrix3> models;
    std::vector<double> betas;
    const int n = camsync::f_beta_8pt(x1, x2, v, &models, &betas);
    std::printf("%d real solutions\n", n);
    for (int k = 0; k < n; ++k) std::printf("  beta = %+.6f frames\n", betas[k]);
    return 0;
}
