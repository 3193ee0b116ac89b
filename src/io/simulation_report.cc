// Reports of a simulated benchmark suite (simulation_report.h).

#include "tippick/io/simulation_report.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "geometry/input_file.h"
#include "io/yaml_field.h"
#include "io/xml_text.h"
#include "tippick/errors.h"

namespace tippick {
namespace {

using io::XmlEscape;

constexpr std::uintmax_t kMaxTableBytes = 1 << 20;

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (const char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  out.push_back(cell);
  return out;
}

int Count(const std::string& text, const std::string& path, int line, const char* column) {
  char* stop = nullptr;
  const long v = std::strtol(text.c_str(), &stop, 10);
  if (text.empty() || *stop != '\0' || v < 0 || v > 1000000) {
    ThrowInvalidData(path + ": line " + std::to_string(line) + ": " + column + " '" + text + "' is not a count");
  }
  return static_cast<int>(v);
}

std::string Percent(int successes, int trials) {
  if (trials <= 0) return "";
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%.1f", 100.0 * successes / trials);
  return buffer;
}

std::string Failures(const SimulationRow& row) {
  std::string out;
  for (const auto& [reason, count] : row.failures) {
    if (!out.empty()) out += ';';
    out += reason + ":" + std::to_string(count);
  }
  return out;
}

}  // namespace

std::vector<PaperRow> ReadPaperTable(const std::string& path) {
  std::istringstream in(ReadInputFile(path, kMaxTableBytes, "paper table"));
  std::string line;
  const std::vector<std::string> header{"object_id", "object", "mass_g", "task", "platform", "surface", "trials", "successes"};
  if (!std::getline(in, line) || SplitCsvLine(line) != header) {
    ThrowInvalidData(path + ": line 1: the header must be object_id,object,mass_g,task,platform,surface,trials,successes");
  }
  std::vector<PaperRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() != header.size()) {
      ThrowInvalidData(path + ": line " + std::to_string(number) + ": expected 8 columns, got " +
                       std::to_string(cells.size()));
    }
    PaperRow r;
    r.id = Count(cells[0], path, number, "object_id");
    r.object = cells[1];
    r.task = cells[3];
    r.platform = cells[4];
    r.surface = cells[5];
    r.trials = Count(cells[6], path, number, "trials");
    r.successes = Count(cells[7], path, number, "successes");
    if (r.task != "picking" && r.task != "placing") {
      ThrowInvalidData(path + ": line " + std::to_string(number) + ": task must be picking or placing");
    }
    if (r.successes > r.trials) {
      ThrowInvalidData(path + ": line " + std::to_string(number) + ": more successes than trials");
    }
    rows.push_back(r);
  }
  return rows;
}

SimulationTotals TotalsOf(const std::vector<SimulationRow>& rows) {
  SimulationTotals t;
  for (const SimulationRow& r : rows) {
    const bool pick = r.task == Task::kPick;
    (pick ? t.pick_trials : t.place_trials) += r.trials;
    (pick ? t.pick_successes : t.place_successes) += r.successes;
    if (r.plan_status != "solved") ++(pick ? t.pick_cases_without_plan : t.place_cases_without_plan);
    if (r.paper) {
      (pick ? t.paper_pick_trials : t.paper_place_trials) += r.paper->trials;
      (pick ? t.paper_pick_successes : t.paper_place_successes) += r.paper->successes;
    }
  }
  return t;
}

std::string SimulationCsv(const std::vector<SimulationRow>& rows) {
  std::string out =
      "case,task,surface,paper_platform,paper_trials,paper_successes,paper_rate,plan,planner,trials,successes,rate,"
      "failures\n";
  for (const SimulationRow& r : rows) {
    std::string plan = r.plan_status;
    std::replace(plan.begin(), plan.end(), ',', ';');
    out += r.name + "," + ToString(r.task) + "," + r.surface + ",";
    if (r.paper) {
      out += r.paper->platform + "," + std::to_string(r.paper->trials) + "," + std::to_string(r.paper->successes) +
             "," + Percent(r.paper->successes, r.paper->trials);
    } else {
      out += ",,,";
    }
    out += "," + plan + "," + r.planner + "," + std::to_string(r.trials) + "," + std::to_string(r.successes) + "," +
           Percent(r.successes, r.trials) + "," + Failures(r) + "\n";
  }
  return out;
}

std::string SimulationMarkdown(const std::vector<SimulationRow>& rows, const std::string& title,
                               const std::string& settings) {
  const SimulationTotals t = TotalsOf(rows);
  auto rate = [](int s, int n) { return n > 0 ? Percent(s, n) + " % (" + std::to_string(s) + "/" + std::to_string(n) + ")" : std::string("-"); };
  std::string out = "# " + title + "\n\n" + settings + "\n\n";
  out += "| | simulation | paper (hardware) |\n|---|---|---|\n";
  out += "| picking | " + rate(t.pick_successes, t.pick_trials) + " | " +
         rate(t.paper_pick_successes, t.paper_pick_trials) + " |\n";
  out += "| placing | " + rate(t.place_successes, t.place_trials) + " | " +
         rate(t.paper_place_successes, t.paper_place_trials) + " |\n\n";
  if (t.pick_cases_without_plan + t.place_cases_without_plan > 0) {
    out += "Without a plan, so not in the simulation's rates: " + std::to_string(t.pick_cases_without_plan) +
           " picking and " + std::to_string(t.place_cases_without_plan) + " placing cases (the paper's column counts them).";
    // The same rates with every case counted, each case without a plan as that many
    // failed trials as the planned cases had.
    int per_case = 0;
    for (const SimulationRow& r : rows) per_case = std::max(per_case, r.trials);
    if (per_case > 0) {
      out += " Counting each as " + std::to_string(per_case) + " failed trials: picking " +
             rate(t.pick_successes, t.pick_trials + per_case * t.pick_cases_without_plan) + ", placing " +
             rate(t.place_successes, t.place_trials + per_case * t.place_cases_without_plan) + ".";
    }
    out += "\n\n";
  }
  out += "| case | task | surface | paper | simulation | failures | planner | plan |\n|---|---|---|---|---|---|---|---|\n";
  for (const SimulationRow& r : rows) {
    const std::string paper = r.paper ? std::to_string(r.paper->successes) + "/" + std::to_string(r.paper->trials) +
                                            " (" + r.paper->platform + ")"
                                      : "-";
    std::string failures = Failures(r);
    std::replace(failures.begin(), failures.end(), ';', ' ');
    std::string plan = r.plan_status;
    std::replace(plan.begin(), plan.end(), '|', '/');
    out += "| " + r.name + " | " + ToString(r.task) + " | " + r.surface + " | " + paper + " | " +
           (r.trials > 0 ? std::to_string(r.successes) + "/" + std::to_string(r.trials) : "-") + " | " + failures +
           " | " + r.planner + " | " + plan + " |\n";
  }
  return out;
}

std::string SimulationSvg(const std::vector<SimulationRow>& rows, const std::string& title) {
  // One row per case: the name, then two horizontal bars of success rate (0..100 %).
  const int label_w = 290, bar_w = 400, row_h = 22, top = 60;
  const int height = top + row_h * static_cast<int>(rows.size()) + 40;
  const int width = label_w + bar_w + 120;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << ' ' << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"10\" y=\"22\" font-size=\"16\" font-weight=\"bold\">" << XmlEscape(title) << "</text>\n";
  svg << "<rect x=\"" << label_w << "\" y=\"32\" width=\"12\" height=\"8\" fill=\"#9e9e9e\"/><text x=\""
      << label_w + 16 << "\" y=\"40\">paper (hardware)</text>\n";
  svg << "<rect x=\"" << label_w + 140 << "\" y=\"32\" width=\"12\" height=\"8\" fill=\"#1f77b4\"/><text x=\""
      << label_w + 156 << "\" y=\"40\">simulation</text>\n";
  for (int pct = 0; pct <= 100; pct += 25) {
    const int x = label_w + bar_w * pct / 100;
    svg << "<line x1=\"" << x << "\" y1=\"" << top - 6 << "\" x2=\"" << x << "\" y2=\"" << height - 34
        << "\" stroke=\"#ddd\"/><text x=\"" << x << "\" y=\"" << height - 20 << "\" text-anchor=\"middle\">" << pct
        << " %</text>\n";
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SimulationRow& r = rows[i];
    const int y = top + row_h * static_cast<int>(i);
    svg << "<text x=\"" << label_w - 6 << "\" y=\"" << y + 14 << "\" text-anchor=\"end\">" << XmlEscape(r.name)
        << "</text>\n";
    if (r.paper && r.paper->trials > 0) {
      const int w = bar_w * r.paper->successes / r.paper->trials;
      svg << "<rect x=\"" << label_w << "\" y=\"" << y + 2 << "\" width=\"" << w << "\" height=\"8\" fill=\"#9e9e9e\"/>\n";
    }
    if (r.trials > 0) {
      const int w = bar_w * r.successes / r.trials;
      svg << "<rect x=\"" << label_w << "\" y=\"" << y + 11 << "\" width=\"" << w
          << "\" height=\"8\" fill=\"#1f77b4\"/>\n";
      svg << "<text x=\"" << label_w + bar_w + 8 << "\" y=\"" << y + 14 << "\">" << r.successes << "/" << r.trials
          << "</text>\n";
    } else {
      svg << "<text x=\"" << label_w + 4 << "\" y=\"" << y + 19 << "\" fill=\"#b00\">no plan</text>\n";
      svg << "<text x=\"" << label_w + bar_w + 8 << "\" y=\"" << y + 14 << "\" fill=\"#b00\">-</text>\n";
    }
    if (r.paper) {
      svg << "<text x=\"" << label_w + bar_w + 50 << "\" y=\"" << y + 14 << "\" fill=\"#777\">(" << r.paper->successes
          << "/" << r.paper->trials << ")</text>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace tippick
