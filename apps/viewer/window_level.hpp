#pragma once
// Window and level, as radiology viewers set them: the span of normalized values v that the transfer
// function is stretched over. It is a remap of the function's control points, not of the value map,
// so the volume's textures stay as uploaded and only the tables and emptiness change
// (Renderer::set_transfer_function). Window 1 at level 0.5 is the function as given.
#include <string>

#include <strata/core/transfer_function.hpp>
#include <strata/core/volume.hpp>

namespace strata::viewer {

struct WindowLevel {
  double width = 1.0;  // in v: the span the function's [0, 1] is put over
  double level = 0.5;  // in v: its centre
  bool identity() const { return width == 1.0 && level == 0.5; }
};

// The drag of a radiology viewer: `pixels` right widens the window (a drag across a window `size`
// wide multiplies it by 16; multiplicative, so narrow windows get fine control), up raises the level
// (a drag up the window's height moves it by the window's width). Width stays within [1e-4, 16], level
// within one width of [0, 1].
WindowLevel dragged(WindowLevel wl, double dx, double dy, double window_width, double window_height);

// `tf` with its points moved from v to level - width / 2 + v * width, cut to [0, 1]: points beyond are
// dropped and the function's value at 0 and 1 becomes a point there, so it reads the same on [0, 1]
// as the moved function (constant beyond its ends, as before).
TransferFunction windowed(const TransferFunction& tf, WindowLevel wl);

// How the title and the overlay say a window: in the file's values (HU for a CT, through the scene's
// range and the file's rescale; the units' name where the file gives one) for a volume read from a
// file, else (a generated volume) in normalized v.
class ValueUnits {
 public:
  explicit ValueUnits(const Volume& volume);
  double value(double v) const { return v * per_v_ + at_zero_; }  // v in the volume's units
  double width(double w) const { return w * per_v_; }
  double v_of(double value) const { return (value - at_zero_) / per_v_; }  // and back
  double width_of(double width) const { return width / per_v_; }
  const std::string& name() const { return name_; }  // "HU"; "" when the file names none, or for v
  bool file_values() const { return file_values_; }   // false: normalized v
  // "W 400 L 40 HU", "W 0.25 L 0.5"
  std::string describe(WindowLevel wl) const;

 private:
  double per_v_ = 1.0, at_zero_ = 0.0;
  bool file_values_ = false;
  std::string name_;
};

}  // namespace strata::viewer
