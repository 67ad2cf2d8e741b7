// The calib library starts empty; see calib/CMakeLists.txt.
namespace starsim::calib {}
