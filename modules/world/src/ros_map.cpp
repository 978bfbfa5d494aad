// ROS map_server maps: the YAML description and its PGM / PNG image.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "pegnav/world/map_io.hpp"
#include "png_io.hpp"

namespace pegnav {

namespace fs = std::filesystem;

namespace {

/// A gray raster, top row first, with values in [0, maxval].
struct GrayImage {
  int width = 0;
  int height = 0;
  int maxval = 255;
  std::vector<std::uint16_t> value;
};

/// Netpbm header tokens: whitespace-separated, '#' starts a comment up to the end of the line.
class PgmTokens {
 public:
  explicit PgmTokens(const std::string& b) : b_(b) {}
  std::optional<long> number() {
    skip();
    std::size_t start = pos_;
    while (pos_ < b_.size() && std::isdigit(static_cast<unsigned char>(b_[pos_]))) ++pos_;
    if (pos_ == start || pos_ - start > 9) return std::nullopt;
    return std::stol(b_.substr(start, pos_ - start));
  }
  std::size_t pos() const { return pos_; }

 private:
  void skip() {
    while (pos_ < b_.size()) {
      const char c = b_[pos_];
      if (c == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        break;
      }
    }
  }
  const std::string& b_;
  std::size_t pos_ = 2;  // after the magic number
};

Result<GrayImage> read_pgm(const std::string& bytes, const fs::path& file) {
  const std::string name = file.string();
  const bool binary = bytes.compare(0, 2, "P5") == 0;
  PgmTokens tok(bytes);
  GrayImage img;
  const auto w = tok.number(), h = tok.number(), maxval = tok.number();
  if (!w || !h || !maxval)
    return make_error(Errc::invalid_input, name + ": malformed PGM header (width height maxval)");
  if (*w <= 0 || *h <= 0 || *w * *h > (1L << 28))
    return make_error(Errc::invalid_input, name + ": unsupported PGM size " +
                                               std::to_string(*w) + " x " + std::to_string(*h));
  if (*maxval < 1 || *maxval > 65535)
    return make_error(Errc::invalid_input,
                      name + ": PGM maxval must be in [1, 65535], got " + std::to_string(*maxval));
  img.width = static_cast<int>(*w);
  img.height = static_cast<int>(*h);
  img.maxval = static_cast<int>(*maxval);
  const std::size_t n = static_cast<std::size_t>(*w) * static_cast<std::size_t>(*h);
  // The raster's size is checked against the file before it is allocated: a header of a few
  // bytes must not cost gigabytes (found by tests/fuzz/fuzz_pgm).
  const std::size_t left = bytes.size() - std::min(tok.pos(), bytes.size());
  if (binary) {
    // Exactly one whitespace byte separates the header from the raster.
    std::size_t p = tok.pos();
    if (p >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[p])))
      return make_error(Errc::invalid_input, name + ": malformed PGM header (no raster)");
    ++p;
    const std::size_t bpp = img.maxval > 255 ? 2 : 1;
    if (bytes.size() - p < n * bpp)
      return make_error(Errc::invalid_input,
                        name + ": truncated PGM raster: expected " + std::to_string(n * bpp) +
                            " bytes, got " + std::to_string(bytes.size() - p));
    img.value.resize(n);
    const auto* d = reinterpret_cast<const unsigned char*>(bytes.data() + p);
    for (std::size_t i = 0; i < n; ++i)
      img.value[i] = bpp == 1 ? d[i] : static_cast<std::uint16_t>((d[2 * i] << 8) | d[2 * i + 1]);
  } else {
    // Each value is a digit or more, and whitespace separates it from the header and the next.
    if (left < 2 * n)
      return make_error(Errc::invalid_input,
                        name + ": truncated P2 raster: " + std::to_string(n) +
                            " values need at least " + std::to_string(2 * n) + " bytes, got " +
                            std::to_string(left));
    img.value.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto v = tok.number();
      if (!v)
        return make_error(Errc::invalid_input, name + ": truncated or malformed P2 raster at pixel " +
                                                   std::to_string(i));
      img.value[i] = static_cast<std::uint16_t>(std::min<long>(*v, 65535));
    }
  }
  for (auto v : img.value)
    if (v > img.maxval)
      return make_error(Errc::invalid_input, name + ": PGM value " + std::to_string(v) +
                                                 " exceeds maxval " + std::to_string(img.maxval));
  return img;
}

/// map_server reads colour images as the mean of their colour channels (alpha ignored).
GrayImage gray_of(const detail::RgbaImage& rgba) {
  GrayImage g;
  g.width = rgba.width;
  g.height = rgba.height;
  g.maxval = 255;
  g.value.resize(rgba.rgba.size() / 4);
  for (std::size_t i = 0; i < g.value.size(); ++i) {
    const auto* p = &rgba.rgba[4 * i];
    g.value[i] = static_cast<std::uint16_t>(std::lround((p[0] + p[1] + p[2]) / 3.0));
  }
  return g;
}

Result<GrayImage> read_map_image(const fs::path& file) {
  auto bytes = detail::read_file_bytes(file);
  if (!bytes) return std::move(bytes).error();
  if (bytes->compare(0, 2, "P5") == 0 || bytes->compare(0, 2, "P2") == 0)
    return read_pgm(*bytes, file);
  if (bytes->size() >= 8 && bytes->compare(1, 3, "PNG") == 0) {
    auto png = detail::decode_png_rgba(*bytes, file);
    if (!png) return std::move(png).error();
    return gray_of(*png);
  }
  return make_error(Errc::invalid_input,
                    file.string() + ": unsupported map image format (expected PGM P5/P2 or PNG)");
}

/// A required YAML field, with errors naming the file and the field.
template <class T>
Result<T> field(const YAML::Node& root, const std::string& key, const std::string& file,
                std::string_view expected) {
  const YAML::Node n = root[key];
  if (!n) return make_error(Errc::invalid_input, file + ": missing field '" + key + "'");
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    return make_error(Errc::invalid_input, file + ": field '" + key + "': expected " +
                                               std::string(expected));
  }
}

enum class Mode { trinary, scale, raw };

}  // namespace

Result<OccupancyGrid> read_ros_map(const fs::path& yaml_file) {
  const std::string name = yaml_file.string();
  auto text = detail::read_file_bytes(yaml_file);
  if (!text) return std::move(text).error();
  YAML::Node root;
  try {
    root = YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    return make_error(Errc::invalid_input, name + ":" + std::to_string(e.mark.line + 1) +
                                               ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap())
    return make_error(Errc::invalid_input, name + ": expected a map_server YAML mapping");

  auto image = field<std::string>(root, "image", name, "a file name");
  if (!image) return std::move(image).error();
  auto res = field<double>(root, "resolution", name, "a number (metres per pixel)");
  if (!res) return std::move(res).error();
  if (!std::isfinite(*res) || *res <= 0.0)
    return make_error(Errc::invalid_input, name + ": field 'resolution' must be positive");
  auto origin = field<std::vector<double>>(root, "origin", name, "a list [x, y, yaw]");
  if (!origin) return std::move(origin).error();
  if (origin->size() != 3 || !std::isfinite((*origin)[0]) || !std::isfinite((*origin)[1]) ||
      !std::isfinite((*origin)[2]))
    return make_error(Errc::invalid_input,
                      name + ": field 'origin': expected a list of 3 finite numbers [x, y, yaw]");
  if (std::abs((*origin)[2]) > 1e-9)
    return make_error(Errc::invalid_input,
                      name + ": field 'origin': yaw " + std::to_string((*origin)[2]) +
                          " is not supported (rotated maps); re-save the map with yaw 0");
  // map_server accepts negate as 0/1; a YAML boolean is taken too.
  bool negate = false;
  if (!root["negate"])
    return make_error(Errc::invalid_input, name + ": missing field 'negate'");
  try {
    const auto s = root["negate"].as<std::string>();
    if (s == "0" || s == "false" || s == "False") negate = false;
    else if (s == "1" || s == "true" || s == "True") negate = true;
    else throw YAML::Exception(YAML::Mark::null_mark(), "");
  } catch (const YAML::Exception&) {
    return make_error(Errc::invalid_input, name + ": field 'negate': expected 0 or 1");
  }
  auto occ_th = field<double>(root, "occupied_thresh", name, "a number in [0, 1]");
  if (!occ_th) return std::move(occ_th).error();
  auto free_th = field<double>(root, "free_thresh", name, "a number in [0, 1]");
  if (!free_th) return std::move(free_th).error();
  if (!(*free_th >= 0.0 && *free_th < *occ_th && *occ_th <= 1.0))
    return make_error(Errc::invalid_input,
                      name + ": fields 'free_thresh' and 'occupied_thresh' must satisfy "
                             "0 <= free_thresh < occupied_thresh <= 1");
  Mode mode = Mode::trinary;
  if (root["mode"]) {
    std::string m;
    try {
      m = root["mode"].as<std::string>();
    } catch (const YAML::Exception&) {
    }
    if (m == "trinary") mode = Mode::trinary;
    else if (m == "scale") mode = Mode::scale;
    else if (m == "raw") mode = Mode::raw;
    else
      return make_error(Errc::invalid_input,
                        name + ": field 'mode': expected trinary, scale or raw, got '" + m + "'");
  }

  fs::path image_path = *image;
  if (image_path.is_relative()) image_path = yaml_file.parent_path() / image_path;
  auto img = read_map_image(image_path);
  if (!img) return std::move(img).error().with_context(name + ": image");

  const int w = img->width, h = img->height;
  OccupancyGrid grid(w, h, *res, {(*origin)[0], (*origin)[1]}, Cell::unknown);
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const double v = img->value[static_cast<std::size_t>(row) * static_cast<std::size_t>(w) +
                                  static_cast<std::size_t>(col)];
      double occ;
      if (mode == Mode::raw) {
        // Raw: the value is the occupancy in percent; above 100 (e.g. 255) is unknown.
        if (v > 100.0) continue;
        occ = v / 100.0;
      } else {
        const double intensity = v / img->maxval;
        occ = negate ? intensity : 1.0 - intensity;
      }
      // Scale mode's intermediate probabilities are neither free nor occupied: unknown here.
      Cell c = Cell::unknown;
      if (occ > *occ_th) c = Cell::occupied;
      else if (occ < *free_th) c = Cell::free;
      grid.set({col, h - 1 - row}, c);
    }
  return grid;
}

Result<Scenario> load_ros_map(const fs::path& yaml_file, std::optional<Point2> start,
                              std::optional<Point2> goal) {
  const std::string name = yaml_file.string();
  if (!start || !goal)
    return make_error(Errc::invalid_input,
                      name + ": a ROS map has no task: " +
                          (!start && !goal ? "start and goal are"
                           : !start        ? "start is"
                                           : "goal is") +
                          " required (metres in the map frame, e.g. --start x,y --goal x,y)");
  for (Point2 p : {*start, *goal})
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return make_error(Errc::invalid_input, name + ": start and goal must be finite");
  auto grid = read_ros_map(yaml_file);
  if (!grid) return std::move(grid).error();
  if (grid->at(*start) != Cell::free)
    return make_error(Errc::start_occupied,
                      name + ": start (" + std::to_string(start->x) + ", " +
                          std::to_string(start->y) + ") is not in free space (" +
                          (grid->contains(grid->to_cell(*start)) ? "occupied or unknown cell"
                                                                 : "outside the map") +
                          ")");
  Scenario s;
  s.map_id = name;
  s.ground_truth = std::move(*grid);
  s.start = Pose2{start->x, start->y, 0.0};
  s.goals = {*goal};
  return s;
}

}  // namespace pegnav
