#include <cstdio>
#include <opencv2/fisheyetri.hpp>
namespace ft = cv::fisheyetri;

int main() {  // run from the repository root
    std::vector<ft::Camera> rig = ft::readCameras("test/data/kalibr_ds_rig.yaml");  // 2 double-sphere fisheyes
    std::vector<cv::Point3d> X{{-1.06, 1.06, -0.26}};  // 100 degrees off camera 0's axis (world = camera 0)
    std::vector<cv::Point2d> pixels;
    for (const ft::Camera& cam : rig) { cv::Mat uv; ft::projectPoints(X, uv, cam); pixels.push_back(uv.at<cv::Point2d>(0)); }
    ft::TriangulationResult r = ft::triangulate(rig, pixels);  // METHOD_AUTO: the certified optimum
    std::printf("%s, exact %d, point (%.4f, %.4f, %.4f), cost %.12f\n", ft::statusToString(r.status), r.exact,
                r.point[0], r.point[1], r.point[2], r.cost);
    return r.status == ft::STATUS_OK && r.exact ? 0 : 1;
}
