// SPDX-License-Identifier: MIT
// TRC and marker-CSV readers, and reading by extension.
#include "petmoco/motion/markers.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "petmoco/error.hpp"
#include "petmoco/numeric.hpp"
#include "text_util.hpp"

namespace petmoco::motion {
namespace {

using detail::parseNumber;
using detail::split;
using detail::trim;

double unitScale(const std::string& path, const std::string& field, const std::string& units) {
  if (units == "mm") {
    return 1.0;
  }
  if (units == "cm") {
    return 10.0;
  }
  if (units == "m") {
    return 1000.0;
  }
  throw ConfigError(path + ": " + field + ": '" + units + "' is not mm, cm or m");
}

std::string lower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') {
      c = static_cast<char>(c - 'A' + 'a');
    }
  }
  return s;
}

}  // namespace

std::optional<std::size_t> MarkerData::find(const std::string& label) const {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == label) {
      return i;
    }
  }
  return std::nullopt;
}

MarkerData readTrc(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(path + ": cannot open the TRC file");
  }
  auto fail = [&path](int line, const std::string& field, const std::string& why) {
    throw ConfigError(path + ": TRC line " + std::to_string(line) + ", " + field + ": " + why);
  };
  std::vector<std::string> head(5);
  for (int i = 0; i < 5; ++i) {
    if (!std::getline(in, head[static_cast<std::size_t>(i)])) {
      fail(i + 1, "header", "file ends inside the 5-line header");
    }
  }
  if (head[0].rfind("PathFileType", 0) != 0) {
    fail(1, "PathFileType", "the first line does not start with PathFileType: not a TRC file");
  }
  const std::vector<std::string> keys = split(head[1], '\t');
  const std::vector<std::string> values = split(head[2], '\t');
  std::map<std::string, std::string> meta;
  for (std::size_t i = 0; i < keys.size() && i < values.size(); ++i) {
    meta[trim(keys[i])] = trim(values[i]);
  }
  auto meta_number = [&](const std::string& key) {
    const auto it = meta.find(key);
    double v = 0.0;
    if (it == meta.end()) {
      fail(2, key, "missing from the header");
    }
    if (!parseNumber(it->second, v) || std::isnan(v)) {
      fail(3, key, "'" + it->second + "' is not a number");
    }
    return v;
  };
  const double rate = meta_number("DataRate");
  if (rate <= 0.0) {
    fail(3, "DataRate", "must be > 0");
  }
  std::size_t num_frames = 0;
  if (!toIntegral(meta_number("NumFrames"), std::size_t{0}, detail::kMaxFrames, num_frames)) {
    fail(3, "NumFrames",
         "'" + meta["NumFrames"] + "' is not a whole number 0.." +
             std::to_string(detail::kMaxFrames));
  }
  std::size_t m = 0;
  if (!toIntegral(meta_number("NumMarkers"), std::size_t{1}, detail::kMaxMarkers, m)) {
    fail(3, "NumMarkers",
         "'" + meta["NumMarkers"] + "' is not a whole number 1.." +
             std::to_string(detail::kMaxMarkers));
  }
  const double scale =
      unitScale(path, "TRC line 3, Units", meta.count("Units") ? meta["Units"] : "");

  std::vector<std::string> labels;
  const std::vector<std::string> label_fields = split(head[3], '\t');
  for (std::size_t i = 2; i < label_fields.size(); ++i) {
    const std::string l = trim(label_fields[i]);
    if (!l.empty()) {
      labels.push_back(l);
    }
  }
  if (labels.size() != m) {
    fail(4, "marker labels",
         std::to_string(labels.size()) + " labels but NumMarkers is " + std::to_string(m));
  }
  MarkerData out;
  out.source = path;
  out.labels = labels;
  out.rate_hz = rate;
  std::string line;
  int line_no = 5;
  detail::UniformFrames uniform(rate);
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) {
      continue;
    }
    const std::vector<std::string> f = split(line, '\t');
    double frame = 0.0;
    int frame_number = 0;
    if (!parseNumber(f[0], frame) || !toIntegral(frame, frame_number)) {
      fail(line_no, "Frame#", "'" + f[0] + "' is not a frame number");
    }
    double t = std::nan("");
    if (f.size() > 1 && !parseNumber(f[1], t)) {
      fail(line_no, "Time", "'" + f[1] + "' is not a number");
    }
    if (const std::string gap = uniform.add(frame_number, t); !gap.empty()) {
      fail(line_no, "Frame#/Time", gap);
    }
    if (out.frames == 0) {
      out.first_frame = frame_number;
    }
    for (std::size_t k = 0; k < m; ++k) {
      Eigen::Vector3d p;
      bool ok = true;
      for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t col = 2 + 3 * k + a;
        double v = std::nan("");
        if (col < f.size() && !parseNumber(f[col], v)) {
          fail(line_no, labels[k] + " column " + std::to_string(col + 1),
               "'" + f[col] + "' is not a number");
        }
        ok = ok && !std::isnan(v);
        p[static_cast<Eigen::Index>(a)] = v * scale;
        if (ok && !(std::abs(v * scale) <= detail::kMaxCoordinateMm)) {
          fail(line_no, labels[k] + " column " + std::to_string(col + 1),
               "'" + f[col] + "' is beyond +-" +
                   std::to_string(static_cast<int>(detail::kMaxCoordinateMm)) +
                   " mm (no capture volume is that large)");
        }
      }
      out.xyz.push_back(ok ? p : Eigen::Vector3d::Constant(std::nan("")));
      out.valid.push_back(ok ? 1 : 0);
    }
    ++out.frames;
  }
  if (out.frames != num_frames) {
    fail(3, "NumFrames",
         "says " + meta["NumFrames"] + " but the file has " + std::to_string(out.frames) +
             " data rows");
  }
  if (out.frames == 0) {
    fail(line_no, "data", "no data rows");
  }
  return out;
}

MarkerData readMarkerCsv(const std::string& path) {
  detail::CsvRows rows(path, "marker CSV");
  auto fail = [&rows](int line, const std::string& field, const std::string& why) {
    rows.fail(line, field, why);
  };
  std::vector<std::string> header;
  rows.next(header);
  int line_no = rows.line();
  if (header.size() < 5 || trim(header[0]) != "frame" || trim(header[1]) != "time_s") {
    fail(line_no, "header", "expected 'frame,time_s,<marker>_x,<marker>_y,<marker>_z,...'");
  }
  if ((header.size() - 2) % 3 != 0) {
    fail(line_no, "header",
         std::to_string(header.size() - 2) + " marker columns is not a multiple of 3");
  }
  MarkerData out;
  out.source = path;
  for (std::size_t c = 2; c < header.size(); c += 3) {
    const std::string x = trim(header[c]);
    if (x.size() < 3 || x.compare(x.size() - 2, 2, "_x") != 0) {
      fail(line_no, "column " + std::to_string(c + 1), "'" + x + "' does not end in _x");
    }
    const std::string stem = x.substr(0, x.size() - 2);
    if (trim(header[c + 1]) != stem + "_y" || trim(header[c + 2]) != stem + "_z") {
      fail(line_no, "columns " + std::to_string(c + 2) + "-" + std::to_string(c + 3),
           "expected " + stem + "_y," + stem + "_z");
    }
    out.labels.push_back(stem);
  }
  const std::size_t m = out.labels.size();
  std::vector<double> times;
  std::vector<int> frame_numbers;
  std::vector<int> frame_lines;
  std::vector<std::string> f;
  while (rows.next(f)) {
    line_no = rows.line();
    rows.requireWidth(f, header.size());
    double frame = 0.0;
    double t = 0.0;
    int frame_number = 0;
    if (!parseNumber(f[0], frame) || !toIntegral(frame, frame_number)) {
      fail(line_no, "frame", "'" + f[0] + "' is not a frame number");
    }
    if (!parseNumber(f[1], t) || std::isnan(t)) {
      fail(line_no, "time_s", "'" + f[1] + "' is not a number");
    }
    if (!times.empty() && t <= times.back()) {
      fail(line_no, "time_s", "does not increase");
    }
    if (!frame_numbers.empty() && frame_number != frame_numbers.back() + 1) {
      fail(line_no, "frame", detail::frameGapMessage(frame_numbers.back(), frame_number));
    }
    if (times.empty()) {
      out.first_frame = frame_number;
    }
    times.push_back(t);
    frame_numbers.push_back(frame_number);
    frame_lines.push_back(line_no);
    for (std::size_t k = 0; k < m; ++k) {
      Eigen::Vector3d p;
      for (std::size_t a = 0; a < 3; ++a) {
        double v = 0.0;
        if (!parseNumber(f[2 + 3 * k + a], v)) {
          fail(line_no, trim(header[2 + 3 * k + a]), "'" + f[2 + 3 * k + a] + "' is not a number");
        }
        if (!std::isnan(v) && !(std::abs(v) <= detail::kMaxCoordinateMm)) {
          fail(line_no, trim(header[2 + 3 * k + a]),
               "'" + f[2 + 3 * k + a] + "' is beyond +-" +
                   std::to_string(static_cast<int>(detail::kMaxCoordinateMm)) +
                   " mm (no capture volume is that large)");
        }
        p[static_cast<Eigen::Index>(a)] = v;
      }
      const bool ok = p.allFinite();
      out.xyz.push_back(ok ? p : Eigen::Vector3d::Constant(std::nan("")));
      out.valid.push_back(ok ? 1 : 0);
    }
  }
  out.frames = times.size();
  if (out.frames < 2) {
    fail(rows.line(), "data", "needs at least 2 rows to know the rate");
  }
  out.rate_hz = detail::snapRate(static_cast<double>(out.frames - 1) / (times.back() - times[0]));
  detail::UniformFrames uniform(out.rate_hz);
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (const std::string gap = uniform.add(frame_numbers[i], times[i]); !gap.empty()) {
      fail(frame_lines[i], "time_s", gap);
    }
  }
  return out;
}

MarkerData readMarkers(const std::string& path, MarkerFormat format) {
  if (format == MarkerFormat::kAuto) {
    const std::size_t dot = path.find_last_of('.');
    const std::string ext = dot == std::string::npos ? "" : lower(path.substr(dot + 1));
    if (ext == "c3d") {
      format = MarkerFormat::kC3d;
    } else if (ext == "trc") {
      format = MarkerFormat::kTrc;
    } else if (ext == "csv") {
      format = MarkerFormat::kCsv;
    } else {
      throw ConfigError(path + ": unknown marker file extension '" + ext +
                        "' (expected .c3d, .trc or .csv; or give the format)");
    }
  }
  switch (format) {
    case MarkerFormat::kC3d:
      return readC3d(path);
    case MarkerFormat::kTrc:
      return readTrc(path);
    case MarkerFormat::kCsv:
    case MarkerFormat::kAuto:
    default:
      return readMarkerCsv(path);
  }
}

}  // namespace petmoco::motion
