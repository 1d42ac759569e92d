#include "neuroshard/ensemble/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/atomic_file.hpp"
#include "neuroshard/ensemble/method_names.hpp"
#include "neuroshard/ensemble/result_file.hpp"
#include "neuroshard/ensemble/similarity_files.hpp"

namespace neuroshard::ensemble {
namespace {

// Every entry must carry the full R@N curve the files refer to.
void check_results(std::span<const MethodResult> results) {
  for (const MethodResult& result : results) {
    if (result.evaluation.recall_curve.size() < static_cast<std::size_t>(kMaxRecallN)) {
      fail_parameter("result '{}' ({}): evaluation holds R@N up to N = {}, expected N up to {} (use evaluate())",
                     result.method, result.protocol, result.evaluation.recall_curve.size(), kMaxRecallN);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// JSON and CSV

nlohmann::ordered_json entry_to_json(const MethodResult& result) {
  const Evaluation& evaluation = result.evaluation;
  nlohmann::ordered_json entry;
  entry["protocol"] = result.protocol;
  entry["method"] = result.method;
  entry["kind"] = result.kind;
  entry["input"] = result.input;
  entry["regularised"] = result.regularised;
  entry["sequence_length"] = result.sequence_length;
  entry["recommended"] = result.recommended;
  entry["ground_truth"] = result.ground_truth;
  if (!result.similarity_file.empty()) {
    entry["similarity_file"] = result.similarity_file;
    entry["ground_truth_file"] = result.ground_truth_file;
    entry["similarity_reproduces"] = result.similarity_reproduces;
  }
  entry["queries"] = evaluation.queries;
  entry["places"] = evaluation.places;
  entry["silent_queries"] = evaluation.silent;
  entry["p_at_100r"] = evaluation.p_at_100r;
  nlohmann::ordered_json recall_at = nlohmann::ordered_json::object();
  for (const int n : kReportedRecallN) recall_at[std::to_string(n)] = evaluation.recall_at(n);
  entry["recall_at"] = recall_at;
  entry["pr_auc"] = evaluation.pr_auc;
  entry["pr_auc_rule"] = kPrAucRule;
  entry["recall_at_100p"] = evaluation.recall_at_100p;
  entry["ties"] = evaluation.ties;
  nlohmann::ordered_json tuned = nlohmann::ordered_json::array();
  for (const TunedParameter& parameter : result.tuned) {
    tuned.push_back({{"name", parameter.name}, {"value", parameter.value}, {"source", parameter.source}});
  }
  entry["tuned"] = tuned;
  entry["seed"] = result.seed;
  nlohmann::ordered_json seconds = nlohmann::ordered_json::object();
  for (const StageTime& stage : result.stage_seconds) seconds[stage.stage] = stage.seconds;
  entry["stage_seconds"] = seconds;
  entry["software_version"] = result.software_version;
  // Curves as columns: one array per quantity, index i is the i-th threshold of the sweep.
  nlohmann::ordered_json thresholds = nlohmann::ordered_json::array();
  nlohmann::ordered_json precision = nlohmann::ordered_json::array();
  nlohmann::ordered_json recall = nlohmann::ordered_json::array();
  for (const PrecisionRecallPoint& point : evaluation.pr_curve) {
    thresholds.push_back(std::isfinite(point.threshold) ? nlohmann::ordered_json(point.threshold) : nullptr);
    precision.push_back(point.precision);
    recall.push_back(point.recall);
  }
  const nlohmann::ordered_json pr_curve{{"threshold", thresholds}, {"precision", precision}, {"recall", recall}};
  entry["curves"] = {{"precision_recall", pr_curve}, {"recall_at_n", evaluation.recall_curve}};
  return entry;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

std::string tuned_summary(const std::vector<TunedParameter>& tuned) {
  std::string summary;
  for (const TunedParameter& parameter : tuned) {
    if (!summary.empty()) summary += "; ";
    const std::string value = parameter.value.is_string() ? parameter.value.get<std::string>() : parameter.value.dump();
    summary += fmt::format("{}={} ({})", parameter.name, value, parameter.source);
  }
  return summary;
}

// ---------------------------------------------------------------------------------------------
// Charts: one description, drawn by two back ends (OpenCV raster, SVG text).

struct Colour {
  std::uint8_t red, green, blue;
};

// Twenty well separated colours, the first ten of the "tableau" palette; methods beyond twenty
// reuse them.
constexpr std::array<Colour, 20> kPalette{{{31, 119, 180}, {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                                           {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                                           {188, 189, 34},  {23, 190, 207}, {0, 0, 128},     {128, 128, 0},
                                           {0, 128, 128},   {128, 0, 0},    {230, 171, 2},   {102, 166, 30},
                                           {231, 41, 138},  {64, 64, 64},   {251, 128, 114}, {0, 90, 50}}};

struct Point {
  double x, y;
};

struct Series {
  std::string name;
  std::vector<Point> points;  // data coordinates
};

struct Tick {
  double value;
  std::string label;
};

struct Chart {
  std::string title, x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  std::vector<Tick> x_ticks, y_ticks;
  std::vector<Series> series;
  bool markers = false;  // draw a dot at every point
};

// Pixel geometry shared by both back ends: the plot area and the legend column to its right.
struct Layout {
  static constexpr int kWidth = 900, kHeight = 560;
  static constexpr int kLeft = 80, kTop = 50, kRight = 660, kBottom = 490;
  static constexpr int kLegendX = 680, kLegendY = 70, kLegendRow = 22;

  const Chart& chart;
  double pixel_x(double x) const { return kLeft + (x - chart.x_min) / (chart.x_max - chart.x_min) * (kRight - kLeft); }
  double pixel_y(double y) const { return kBottom - (y - chart.y_min) / (chart.y_max - chart.y_min) * (kBottom - kTop); }
};

std::vector<Tick> percent_ticks() {
  std::vector<Tick> ticks;
  for (int percent = 0; percent <= 100; percent += 20) ticks.push_back({percent / 100.0, std::to_string(percent)});
  return ticks;
}

Chart pr_chart(std::span<const MethodResult> results) {
  Chart chart;
  chart.title = "Precision-recall (confidence = best score)";
  chart.x_label = "Recall (%)";
  chart.y_label = "Precision (%)";
  chart.x_ticks = percent_ticks();
  chart.y_ticks = percent_ticks();
  for (const MethodResult& result : results) {
    Series series{result.method, {}};
    for (const PrecisionRecallPoint& point : result.evaluation.pr_curve) series.points.push_back({point.recall, point.precision});
    chart.series.push_back(std::move(series));
  }
  return chart;
}

Chart recall_chart(std::span<const MethodResult> results) {
  Chart chart;
  chart.title = "Recall@N";
  chart.x_label = "N (number of top-ranked places)";
  chart.y_label = "Recall@N (%)";
  chart.x_min = 1;
  chart.x_max = kMaxRecallN;
  chart.x_ticks.push_back({1, "1"});
  for (int n = 5; n <= kMaxRecallN; n += 5) chart.x_ticks.push_back({static_cast<double>(n), std::to_string(n)});
  chart.y_ticks = percent_ticks();
  chart.markers = true;
  for (const MethodResult& result : results) {
    Series series{result.method, {}};
    for (int n = 1; n <= kMaxRecallN; ++n) series.points.push_back({static_cast<double>(n), result.evaluation.recall_at(n)});
    chart.series.push_back(std::move(series));
  }
  return chart;
}

std::string xml_escaped(const std::string& text) {
  std::string escaped;
  for (const char c : text) {
    switch (c) {
      case '&': escaped += "&amp;"; break;
      case '<': escaped += "&lt;"; break;
      case '>': escaped += "&gt;"; break;
      case '"': escaped += "&quot;"; break;
      default: escaped += c;
    }
  }
  return escaped;
}

std::string svg_colour(const Colour& colour) {
  return fmt::format("#{:02x}{:02x}{:02x}", colour.red, colour.green, colour.blue);
}

std::string render_svg(const Chart& chart) {
  const Layout layout{chart};
  using L = Layout;
  std::string svg = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"13\">\n"
      "<rect x=\"0\" y=\"0\" width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"30\" text-anchor=\"middle\" font-size=\"16\">{3}</text>\n",
      L::kWidth, L::kHeight, (L::kLeft + L::kRight) / 2, xml_escaped(chart.title));
  // Grid and ticks.
  svg += "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (const Tick& tick : chart.x_ticks) {
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\"/>\n", layout.pixel_x(tick.value), L::kTop,
                       L::kBottom);
  }
  for (const Tick& tick : chart.y_ticks) {
    svg += fmt::format("<line x1=\"{1}\" y1=\"{0:.1f}\" x2=\"{2}\" y2=\"{0:.1f}\"/>\n", layout.pixel_y(tick.value), L::kLeft,
                       L::kRight);
  }
  svg += "</g>\n";
  svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", L::kLeft,
                     L::kTop, L::kRight - L::kLeft, L::kBottom - L::kTop);
  svg += "<g stroke=\"black\">\n";
  for (const Tick& tick : chart.x_ticks) {
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\"/>\n", layout.pixel_x(tick.value),
                       L::kBottom, L::kBottom + 5);
  }
  for (const Tick& tick : chart.y_ticks) {
    svg += fmt::format("<line x1=\"{1}\" y1=\"{0:.1f}\" x2=\"{2}\" y2=\"{0:.1f}\"/>\n", layout.pixel_y(tick.value),
                       L::kLeft - 5, L::kLeft);
  }
  svg += "</g>\n";
  for (const Tick& tick : chart.x_ticks) {
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", layout.pixel_x(tick.value),
                       L::kBottom + 20, xml_escaped(tick.label));
  }
  for (const Tick& tick : chart.y_ticks) {
    svg += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\" dominant-baseline=\"middle\">{}</text>\n",
                       L::kLeft - 8, layout.pixel_y(tick.value), xml_escaped(tick.label));
  }
  svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", (L::kLeft + L::kRight) / 2,
                     L::kBottom + 45, xml_escaped(chart.x_label));
  svg += fmt::format("<text x=\"25\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 25 {0})\">{1}</text>\n",
                     (L::kTop + L::kBottom) / 2, xml_escaped(chart.y_label));
  // One polyline per series; the legend uses <line> so that polylines are the curves only.
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    const Series& series = chart.series[s];
    const std::string colour = svg_colour(kPalette[s % kPalette.size()]);
    std::string points;
    for (const Point& point : series.points) {
      points += fmt::format("{}{:.2f},{:.2f}", points.empty() ? "" : " ", layout.pixel_x(point.x), layout.pixel_y(point.y));
    }
    svg += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"2\" points=\"{}\"><title>{}</title></polyline>\n",
                       colour, points, xml_escaped(series.name));
    if (chart.markers || series.points.size() == 1) {
      for (const Point& point : series.points) {
        svg += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3\" fill=\"{}\"/>\n", layout.pixel_x(point.x),
                           layout.pixel_y(point.y), colour);
      }
    }
    const int row_y = L::kLegendY + static_cast<int>(s) * L::kLegendRow;
    svg += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"3\"/>\n", L::kLegendX, row_y,
                       L::kLegendX + 30, row_y, colour);
    svg += fmt::format("<text x=\"{}\" y=\"{}\" dominant-baseline=\"middle\">{}</text>\n", L::kLegendX + 38, row_y,
                       xml_escaped(series.name));
  }
  svg += "</svg>\n";
  return svg;
}

// --- raster back end

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.5;
const cv::Scalar kBlack(0, 0, 0);

cv::Scalar cv_colour(const Colour& colour) { return cv::Scalar(colour.blue, colour.green, colour.red); }

// Draws `text` with its anchor at `at`: horizontal 0 = left, 0.5 = centre, 1 = right; vertically centred.
void put_text(cv::Mat& image, const std::string& text, cv::Point at, double horizontal, double scale = kFontScale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  const cv::Point origin(at.x - static_cast<int>(horizontal * size.width), at.y + size.height / 2);
  cv::putText(image, text, origin, kFont, scale, kBlack, 1, cv::LINE_AA);
}

// OpenCV draws text horizontally only: draw on a strip and rotate it a quarter turn.
void put_vertical_text(cv::Mat& image, const std::string& text, cv::Point centre) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, kFontScale, 1, &baseline);
  cv::Mat strip(size.height + baseline + 4, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(strip, text, cv::Point(2, size.height + 2), kFont, kFontScale, kBlack, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect target(centre.x - rotated.cols / 2, centre.y - rotated.rows / 2, rotated.cols, rotated.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, image.cols, image.rows);
  rotated(cv::Rect(clipped.x - target.x, clipped.y - target.y, clipped.width, clipped.height)).copyTo(image(clipped));
}

std::vector<std::uint8_t> render_png(const Chart& chart) {
  const Layout layout{chart};
  using L = Layout;
  cv::Mat image(L::kHeight, L::kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  // Sub-pixel coordinates: OpenCV takes fixed-point points with `shift` fractional bits.
  constexpr int kShift = 4;
  const auto to_pixel = [&](const Point& point) {
    return cv::Point(static_cast<int>(std::lround(layout.pixel_x(point.x) * (1 << kShift))),
                     static_cast<int>(std::lround(layout.pixel_y(point.y) * (1 << kShift))));
  };
  put_text(image, chart.title, cv::Point((L::kLeft + L::kRight) / 2, 25), 0.5, 0.6);
  const cv::Scalar grid(221, 221, 221);
  for (const Tick& tick : chart.x_ticks) {
    const int x = static_cast<int>(std::lround(layout.pixel_x(tick.value)));
    cv::line(image, cv::Point(x, L::kTop), cv::Point(x, L::kBottom), grid, 1);
    cv::line(image, cv::Point(x, L::kBottom), cv::Point(x, L::kBottom + 5), kBlack, 1);
    put_text(image, tick.label, cv::Point(x, L::kBottom + 16), 0.5);
  }
  for (const Tick& tick : chart.y_ticks) {
    const int y = static_cast<int>(std::lround(layout.pixel_y(tick.value)));
    cv::line(image, cv::Point(L::kLeft, y), cv::Point(L::kRight, y), grid, 1);
    cv::line(image, cv::Point(L::kLeft - 5, y), cv::Point(L::kLeft, y), kBlack, 1);
    put_text(image, tick.label, cv::Point(L::kLeft - 8, y), 1.0);
  }
  cv::rectangle(image, cv::Point(L::kLeft, L::kTop), cv::Point(L::kRight, L::kBottom), kBlack, 1);
  put_text(image, chart.x_label, cv::Point((L::kLeft + L::kRight) / 2, L::kBottom + 42), 0.5);
  put_vertical_text(image, chart.y_label, cv::Point(25, (L::kTop + L::kBottom) / 2));
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    const Series& series = chart.series[s];
    const cv::Scalar colour = cv_colour(kPalette[s % kPalette.size()]);
    std::vector<cv::Point> points;
    for (const Point& point : series.points) points.push_back(to_pixel(point));
    if (!points.empty()) cv::polylines(image, points, false, colour, 2, cv::LINE_AA, kShift);
    if (chart.markers || points.size() == 1) {
      for (const cv::Point& point : points) cv::circle(image, point, 3 << kShift, colour, cv::FILLED, cv::LINE_AA, kShift);
    }
    const int row_y = L::kLegendY + static_cast<int>(s) * L::kLegendRow;
    cv::line(image, cv::Point(L::kLegendX, row_y), cv::Point(L::kLegendX + 30, row_y), colour, 3, cv::LINE_AA);
    put_text(image, series.name, cv::Point(L::kLegendX + 38, row_y), 0.0);
  }
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", image, png)) throw Error("cannot encode chart '" + chart.title + "' as PNG");
  return png;
}

std::string percent(double fraction) { return fmt::format("{:.1f}", 100.0 * fraction); }

}  // namespace

nlohmann::ordered_json results_to_json(std::span<const MethodResult> results) {
  check_results(results);
  nlohmann::ordered_json document;
  document["format"] = "neuroshard-results";
  document["format_version"] = 1;
  document["results"] = nlohmann::ordered_json::array();
  for (const MethodResult& result : results) document["results"].push_back(entry_to_json(result));
  return document;
}

std::string results_csv(std::span<const MethodResult> results) {
  check_results(results);
  std::vector<std::string> stages;
  for (const MethodResult& result : results) {
    for (const StageTime& stage : result.stage_seconds) {
      if (std::find(stages.begin(), stages.end(), stage.stage) == stages.end()) stages.push_back(stage.stage);
    }
  }
  std::string csv = "protocol,method,kind,input,regularised,sequence_length,recommended,ground_truth,queries,places,silent_queries,p_at_100r";
  for (const int n : kReportedRecallN) csv += fmt::format(",recall_at_{}", n);
  csv += ",pr_auc,recall_at_100p,ties,seed,tuned,software_version";
  for (const std::string& stage : stages) csv += "," + csv_field("seconds_" + stage);
  csv += '\n';
  for (const MethodResult& result : results) {
    const Evaluation& evaluation = result.evaluation;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}", csv_field(result.protocol), csv_field(result.method),
                       csv_field(result.kind), csv_field(result.input), result.regularised, result.sequence_length,
                       result.recommended, csv_field(result.ground_truth), evaluation.queries, evaluation.places, evaluation.silent,
                       evaluation.p_at_100r);
    for (const int n : kReportedRecallN) csv += fmt::format(",{}", evaluation.recall_at(n));
    csv += fmt::format(",{},{},{},{},{},{}", evaluation.pr_auc, evaluation.recall_at_100p, evaluation.ties, result.seed,
                       csv_field(tuned_summary(result.tuned)), csv_field(result.software_version));
    for (const std::string& stage : stages) {
      const auto found = std::find_if(result.stage_seconds.begin(), result.stage_seconds.end(),
                                      [&](const StageTime& time) { return time.stage == stage; });
      csv += found == result.stage_seconds.end() ? std::string(",") : fmt::format(",{}", found->seconds);
    }
    csv += '\n';
  }
  return csv;
}

std::string comparison_table(std::span<const MethodResult> results) {
  check_results(results);
  const std::vector<std::string> header{"protocol", "method", "queries", "P@100R %", "R@5 %", "R@10 %", "R@25 %",
                                        "AUC %",    "R@100P %", "ties",  "silent"};
  std::vector<std::vector<std::string>> rows{header};
  std::vector<std::string> methods;
  for (const MethodResult& result : results) methods.push_back(result.method);
  const ShortNames shown = short_method_names(methods);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const MethodResult& result = results[i];
    const Evaluation& e = result.evaluation;
    rows.push_back({result.protocol, shown.names[i], std::to_string(e.queries), percent(e.p_at_100r), percent(e.recall_at(5)),
                    percent(e.recall_at(10)), percent(e.recall_at(25)), percent(e.pr_auc), percent(e.recall_at_100p),
                    std::to_string(e.ties), std::to_string(e.silent)});
  }
  std::vector<std::size_t> widths(header.size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  // Text columns (protocol, method) left-aligned, numbers right-aligned.
  const auto format_row = [&](const std::vector<std::string>& row) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) line += "  ";
      line += c < 2 ? fmt::format("{:<{}}", row[c], widths[c]) : fmt::format("{:>{}}", row[c], widths[c]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    return line + '\n';
  };
  std::string table = format_row(rows.front());
  std::size_t total_width = 2 * (widths.size() - 1);
  for (const std::size_t width : widths) total_width += width;
  table += std::string(total_width, '-') + '\n';
  for (std::size_t r = 1; r < rows.size(); ++r) table += format_row(rows[r]);
  return table + legend_text(shown);
}

std::string pr_curve_svg(std::span<const MethodResult> results) { return render_svg(pr_chart(results)); }
std::vector<std::uint8_t> pr_curve_png(std::span<const MethodResult> results) { return render_png(pr_chart(results)); }
std::string recall_at_n_svg(std::span<const MethodResult> results) {
  check_results(results);
  return render_svg(recall_chart(results));
}
std::vector<std::uint8_t> recall_at_n_png(std::span<const MethodResult> results) {
  check_results(results);
  return render_png(recall_chart(results));
}

std::string predictions_csv(std::span<const MethodResult> results) {
  check_results(results);
  std::string csv = "query";
  for (const MethodResult& result : results) {
    if (result.evaluation.predictions.size() != results.front().evaluation.predictions.size())
      fail_parameter("predictions: method '{}' has {} queries, '{}' has {}", result.method,
                     result.evaluation.predictions.size(), results.front().method,
                     results.front().evaluation.predictions.size());
    csv += ',';
    csv += csv_field(result.method);
  }
  csv += "\n";
  for (std::size_t q = 0; q < results.front().evaluation.predictions.size(); ++q) {
    csv += std::to_string(q);
    for (const MethodResult& result : results) {
      const std::ptrdiff_t place = result.evaluation.predictions[q];
      csv += place == kNoPrediction ? std::string(",") : fmt::format(",{}", place);
    }
    csv += "\n";
  }
  return csv;
}

namespace {
std::filesystem::path report_file(const std::filesystem::path& folder, std::string_view stem, std::string_view suffix,
                                  std::string_view extension) {
  return folder / fmt::format("{}{}.{}", stem, suffix, extension);
}
}  // namespace

void write_report(const std::filesystem::path& folder, std::span<const MethodResult> results, std::string_view suffix) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw Error(fmt::format("cannot create result folder '{}': {}", folder.string(), error.message()));
  write_file_atomically(report_file(folder, "results", suffix, "csv"), results_csv(results));
  write_file_atomically(report_file(folder, "pr_curve", suffix, "png"), pr_curve_png(results));
  write_file_atomically(report_file(folder, "pr_curve", suffix, "svg"), pr_curve_svg(results));
  write_file_atomically(report_file(folder, "recall_at_n", suffix, "png"), recall_at_n_png(results));
  write_file_atomically(report_file(folder, "recall_at_n", suffix, "svg"), recall_at_n_svg(results));
  write_file_atomically(report_file(folder, "results", suffix, "json"), results_file_text(results));
}

void remove_report(const std::filesystem::path& folder, std::string_view suffix) {
  const std::pair<const char*, const char*> files[] = {{"results", "json"},  {"results", "csv"},
                                                       {"pr_curve", "png"}, {"pr_curve", "svg"},
                                                       {"recall_at_n", "png"}, {"recall_at_n", "svg"}};
  for (const auto& [stem, extension] : files) {
    const std::filesystem::path file = report_file(folder, stem, suffix, extension);
    std::error_code error;
    std::filesystem::remove(file, error);
    if (error) throw Error(fmt::format("cannot remove '{}': {}", file.string(), error.message()));
  }
  remove_similarity_files(folder, suffix);
}

}  // namespace neuroshard::ensemble
