// `spacedyn view` and reproduce's index.html through the real binary: usage, refusals, how the
// page is written, the embedded poses against the CSV, and the page in headless Chromium.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "process_runner.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using spacedyn::test::ProcessOptions;
using spacedyn::test::ProcessResult;
using spacedyn::test::run_process;

const char* const kViewChromium = "/usr/bin/chromium";

ProcessResult view_tool(std::vector<std::string> args, const ProcessOptions& options = {}) {
  args.insert(args.begin(), SPACEDYN_CLI_PATH);
  return run_process(args, options);
}

fs::path view_fresh_dir(const std::string& name) {
  return spacedyn::test::temp_dir("view_" + name);
}

std::string view_slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void view_put(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

std::vector<std::string> view_split(const std::string& line, char sep) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t k = line.find(sep, start);
    if (k == std::string::npos) {
      fields.push_back(line.substr(start));
      return fields;
    }
    fields.push_back(line.substr(start, k - start));
    start = k + 1;
  }
}

// a trajectory CSV: its header and rows (cells as text)
struct ViewCsv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return static_cast<int>(c);
    return -1;
  }
  double at(std::size_t row, const std::string& name) const {
    return std::stod(rows.at(row).at(static_cast<std::size_t>(column(name))));
  }
  // the row whose t is exactly t, or -1
  long row_at(double t) const {
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (std::stod(rows[r][0]) == t) return static_cast<long>(r);
    return -1;
  }
};

ViewCsv view_read_csv(const fs::path& p) {
  ViewCsv csv;
  std::istringstream in(view_slurp(p));
  std::string line;
  std::getline(in, line);
  csv.header = view_split(line, ',');
  while (std::getline(in, line))
    if (!line.empty()) csv.rows.push_back(view_split(line, ','));
  return csv;
}

std::string view_join(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + fields[i];
  return s;
}

std::string view_csv_text(const ViewCsv& csv) {
  std::string s = view_join(csv.header) + "\n";
  for (const auto& r : csv.rows) s += view_join(r) + "\n";
  return s;
}

// the page's data block
nlohmann::json view_data_block(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"spacedyn-data\">";
  const std::size_t a = page.find(open);
  if (a == std::string::npos) return nullptr;
  const std::size_t b = page.find("</script>", a);
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

// one run of the rrc7 (sc_nsm from configuration 1), shared by the tests of this file
class ViewRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(view_fresh_dir("run"));
    const ProcessResult r = view_tool({"teleop", "--law", "sc_nsm", "--config", "1", "--t-max",
                                       "0.6", "--out", (*dir_ / "run.csv").string()});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path csv_path() { return *dir_ / "run.csv"; }
  static fs::path dir() { return *dir_; }
  static fs::path* dir_;
};
fs::path* ViewRun::dir_ = nullptr;

TEST_F(ViewRun, UsageAndItsErrors) {
  ProcessResult r = view_tool({"view", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("usage: spacedyn view RUN.csv --model MODEL", 0), 0u) << r.out;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"view"},
        {"view", csv_path().string()},
        {"view", "--model", "rrc7"},
        {"view", csv_path().string(), "--model"},
        {"view", csv_path().string(), "--model", "rrc7", "--samples", "1"},
        {"view", csv_path().string(), "--model", "rrc7", "--endpoint", "1"},
        {"view", csv_path().string(), "--model", "rrc7", "--bogus"},
        {"view", csv_path().string(), "--model", "rrc7", "-o", ""},
        {"view", csv_path().string(), "extra", "--model", "rrc7"},
        {"view", csv_path().string(), "--model", "rrc7", "-o", csv_path().string()}}) {
    r = view_tool(args);
    EXPECT_EQ(r.status, 2) << args.back();
    EXPECT_EQ(r.err.rfind("spacedyn view: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(view_read_csv(csv_path()).header.size(), 34u) << "the run is intact";
}

TEST_F(ViewRun, RefusesBadCsvWithFileLineRuleAndText) {
  const ViewCsv good = view_read_csv(csv_path());
  ASSERT_EQ(good.header.size(), 34u);
  ASSERT_GT(good.rows.size(), 10u);
  struct Case {
    std::string name, text, expected;
  };
  std::vector<Case> cases;
  ViewCsv c = good;
  // the CSV of an older spacedyn: no base pose
  for (auto& row : c.rows) row.resize(27);
  c.header.resize(27);
  cases.push_back({"old", view_csv_text(c), "bad.csv:1: no base pose columns"});
  c = good;
  c.rows[4].pop_back();
  cases.push_back({"short_row", view_csv_text(c), "bad.csv:6: 33 fields, expected 34"});
  c = good;
  c.rows[2][3] = "nan";
  cases.push_back({"nan", view_csv_text(c), "bad.csv:4: column 'q3': not a finite number: 'nan'"});
  c = good;
  c.rows[7][10] = "1e999";
  cases.push_back({"inf", view_csv_text(c), "bad.csv:9: column 'dq3': not a finite number"});
  c = good;
  c.rows[1][0] = "0x1p-3";
  cases.push_back({"hex", view_csv_text(c), "bad.csv:3: column 't': not a finite number"});
  c = good;
  c.rows[3][30] = "2";
  cases.push_back({"quaternion", view_csv_text(c), "bad.csv:5: base_qw..base_qz: not a unit"});
  c = good;
  c.rows[5][0] = "-1";
  cases.push_back({"time", view_csv_text(c), "bad.csv:7: t goes back in time: '-1'"});
  c = good;
  c.rows.front()[15] = std::to_string(std::stod(c.rows.front()[15]) + 0.01);
  cases.push_back({"other_model", view_csv_text(c), "bad.csv:2: pe_x..pe_z are 0.01"});
  // six joints: the header of another model
  c = good;
  c.header.erase(c.header.begin() + 7);
  cases.push_back({"q_count", view_csv_text(c), "bad.csv:1: the header has 6 joint columns"});
  c = good;
  c.header[20] = "sigma";
  cases.push_back({"name", view_csv_text(c), "bad.csv:1: column 21 is not 'sigma_min'"});
  cases.push_back({"empty", "", "bad.csv:1: no header line"});
  cases.push_back({"header_only", view_join(good.header) + "\n", "no samples after the header"});
  cases.push_back({"binary", std::string("\0\xff\x01,\n\x7f", 6), "bad.csv:1: the header has 0"});
  const fs::path d = view_fresh_dir("bad");
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    view_put(d / "bad.csv", k.text);
    const ProcessResult r = view_tool(
        {"view", (d / "bad.csv").string(), "--model", "rrc7", "-o", (d / "bad.html").string()});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(k.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(d / "bad.html"));
  }
  // the CSV of rrc7 (7 joints) with a six-joint model
  {
    const ProcessResult r = view_tool({"view", csv_path().string(), "--model",
                                       std::string(SPACEDYN_TEST_DATA_DIR) + "/urdf/arm6.urdf",
                                       "-o", (d / "bad.html").string()});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("run.csv:1: the header has 7 joint columns (q1..), the model 6"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(d / "bad.html"));
  }
  // not a regular file, no file
  for (const std::string& input : {d.string(), (d / "missing.csv").string()}) {
    const ProcessResult r =
        view_tool({"view", input, "--model", "rrc7", "-o", (d / "bad.html").string()});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("cannot read"), std::string::npos) << r.err;
  }
  fs::remove_all(d);
}

TEST_F(ViewRun, EmbeddedPosesAreTheLibrarysAndMatchTheCsv) {
  const fs::path page = dir() / "poses.html";
  const ProcessResult r = view_tool(
      {"view", csv_path().string(), "--model", "rrc7", "--samples", "50", "-o", page.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = view_slurp(page);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("REVISION=\"111\""), std::string::npos) << "three.js is embedded";
  EXPECT_EQ(html.find("src=\"http"), std::string::npos) << "nothing is fetched";
  const nlohmann::json data = view_data_block(html);
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["format"], "spacedyn-view");
  ASSERT_EQ(data["runs"].size(), 1u);
  const nlohmann::json& s = data["runs"][0]["samples"];
  const ViewCsv csv = view_read_csv(csv_path());
  const std::size_t k = s["t"].size();
  // at most 50 + 1 rows, the first and the last of the CSV among them
  EXPECT_GE(k, 40u);
  EXPECT_LE(k, 51u);
  EXPECT_EQ(s["t"][0].get<double>(), csv.at(0, "t"));
  EXPECT_EQ(s["t"][k - 1].get<double>(), csv.at(csv.rows.size() - 1, "t"));
  double base_travel = 0.0, centroid_drift = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    const long row = csv.row_at(s["t"][i].get<double>());
    ASSERT_GE(row, 0) << i;
    const auto r_ = static_cast<std::size_t>(row);
    // forward kinematics from the row's q and base pose gives the row's end point
    const char* pe[] = {"pe_x", "pe_y", "pe_z"};
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s["end"][i][c].get<double>(), csv.at(r_, pe[c]), 1e-12);
    // the base pose as written
    const char* base[] = {"base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
    for (int c = 0; c < 7; ++c) EXPECT_EQ(s["base"][i][c].get<double>(), csv.at(r_, base[c]));
    base_travel = std::max(
        base_travel, std::hypot(s["base"][i][0].get<double>() - s["base"][0][0].get<double>(),
                                s["base"][i][2].get<double>() - s["base"][0][2].get<double>()));
    // zero momentum: the system centroid stays where it was (to the 7 digits embedded)
    for (int c = 0; c < 3; ++c)
      centroid_drift = std::max(centroid_drift, std::abs(s["centroid"][i][c].get<double>() -
                                                         s["centroid"][0][c].get<double>()));
    EXPECT_EQ(s["joints"][i].size(), 42u);
    EXPECT_EQ(s["bodies"][i].size(), 56u);
    EXPECT_EQ(s["qd"][i].size(), 7u);
  }
  EXPECT_GT(base_travel, 1e-4) << "the base moves in reaction (the test is not trivial)";
  EXPECT_LT(centroid_drift, 1e-6);
  // no NaN, Infinity or null in the data block: numbers, strings and booleans only
  const std::size_t from = html.find("id=\"spacedyn-data\"");
  const std::string block = html.substr(from, html.find("</script>", from) - from);
  for (const char* bad : {"NaN", "Infinity", "null"})
    EXPECT_EQ(block.find(bad), std::string::npos) << bad;
}

TEST_F(ViewRun, WritesAtomicallyBesideTheRunOrInPlaceOnDevices) {
  const fs::path d = view_fresh_dir("write");
  fs::copy_file(csv_path(), d / "run.csv");
  // the default output: RUN.html beside RUN
  ProcessResult r = view_tool({"view", (d / "run.csv").string(), "--model", "rrc7"});
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(d / "run.html"));
  const std::string page = view_slurp(d / "run.html");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  EXPECT_EQ(files, 2u) << "no temporary left";
  // a failed write (a file-size limit: a full disk) leaves the old page as it was
  ProcessOptions small;
  small.file_size = 100000;
  r = view_tool(
      {"view", (d / "run.csv").string(), "--model", "rrc7", "-o", (d / "run.html").string()},
      small);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(view_slurp(d / "run.html"), page);
  // a missing directory
  r = view_tool({"view", (d / "run.csv").string(), "--model", "rrc7", "-o",
                 (d / "no" / "such.html").string()});
  EXPECT_EQ(r.status, 1) << r.err;
  // standard output and a FIFO are written in place
  r = view_tool({"view", (d / "run.csv").string(), "--model", "rrc7", "-o", "/dev/stdout"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, page);
  const fs::path fifo = d / "page.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string through_fifo;
  std::thread reader([&] { through_fifo = view_slurp(fifo); });
  r = view_tool({"view", (d / "run.csv").string(), "--model", "rrc7", "-o", fifo.string()});
  reader.join();
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(through_fifo, page);
  EXPECT_TRUE(fs::is_fifo(fifo)) << "never renamed over";
  fs::remove_all(d);
}

// the state the page writes for #t=..., read back through headless Chromium's --dump-dom
nlohmann::json view_browser_state(const fs::path& page, const std::string& fragment,
                                  const fs::path& profile) {
  ProcessOptions o;
  o.timeout_s = 120;
  const ProcessResult r = run_process(
      {kViewChromium, "--headless", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader",
       "--enable-unsafe-swiftshader", "--user-data-dir=" + profile.string(), "--dump-dom",
       "file://" + page.string() + "#" + fragment},
      o);
  EXPECT_EQ(r.status, 0) << r.err;
  const std::string open = "<pre id=\"spacedyn-state\">";
  const std::size_t a = r.out.find(open);
  if (a == std::string::npos) return nullptr;
  const std::size_t b = r.out.find("</pre>", a);
  std::string text = r.out.substr(a + open.size(), b - a - open.size());
  // the text node as serialised: &amp; &lt; &gt;
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t k = text.find(entity); k != std::string::npos; k = text.find(entity, k))
      text.replace(k, entity.size(), c);
  }
  return nlohmann::json::parse(text, nullptr, false);
}

TEST_F(ViewRun, BrowserShowsTheCsvStateAtAGivenTime) {
  if (::access(kViewChromium, X_OK) != 0) GTEST_SKIP() << kViewChromium << " is not installed";
  const fs::path page = dir() / "browser.html";
  ProcessResult r = view_tool(
      {"view", csv_path().string(), "--model", "rrc7", "--samples", "200", "-o", page.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const ViewCsv csv = view_read_csv(csv_path());
  const nlohmann::json data = view_data_block(view_slurp(page));
  const nlohmann::json& times = data["runs"][0]["samples"]["t"];
  const fs::path profile = dir() / "chromium-profile";
  for (const double t : {0.0, 0.25, 0.4321, 0.6, 99.0}) {
    SCOPED_TRACE(t);
    std::ostringstream fragment;
    fragment.precision(17);
    fragment << "t=" << t;
    const nlohmann::json state = view_browser_state(page, fragment.str(), profile);
    ASSERT_TRUE(state.is_object()) << state;
    ASSERT_EQ(state["panes"].size(), 1u);
    const nlohmann::json& p = state["panes"][0];
    // the sample shown: the last kept one at or before t (t clamped to the run)
    const auto k = p["sample"].get<std::size_t>();
    ASSERT_LT(k, times.size());
    const double tk = times[k].get<double>();
    EXPECT_EQ(p["t"].get<double>(), tk);
    EXPECT_LE(tk, std::max(t, times[0].get<double>()));
    if (k + 1 < times.size()) {
      EXPECT_GT(times[k + 1].get<double>(), t);
    }
    const long row = csv.row_at(tk);
    ASSERT_GE(row, 0);
    const auto r_ = static_cast<std::size_t>(row);
    const char* pe[] = {"pe_x", "pe_y", "pe_z"};
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(p["end_point"][c].get<double>(), csv.at(r_, pe[c]), 1e-9) << pe[c];
    const char* q[] = {"base_qw", "base_qx", "base_qy", "base_qz"};
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(p["base_quaternion"][c].get<double>(), csv.at(r_, q[c]), 1e-9) << q[c];
    const char* b[] = {"base_x", "base_y", "base_z"};
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(p["base_position"][c].get<double>(), csv.at(r_, b[c]), 1e-9) << b[c];
  }
}

TEST(ViewLongRun, AThirtySecondRunMakesAPageUnderFiveMegabytesThatLoads) {
#if defined(SPACEDYN_TEST_SANITIZED)
  GTEST_SKIP() << "a 30 s run: measured in the Release build";
#endif
  const fs::path d = view_fresh_dir("long");
  ProcessOptions o;
  o.timeout_s = 300;
  ProcessResult r = view_tool({"teleop", "--law", "sc_nsm", "--config", "1", "--t-max", "30",
                               "--out", (d / "run.csv").string()},
                              o);
  ASSERT_EQ(r.status, 0) << r.err;
  r = view_tool({"view", (d / "run.csv").string(), "--model", "rrc7"}, o);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LT(fs::file_size(d / "run.html"), 5u << 20);
  const nlohmann::json data = view_data_block(view_slurp(d / "run.html"));
  const std::size_t k = data["runs"][0]["samples"]["t"].size();
  EXPECT_GT(k, 1400u);
  EXPECT_LE(k, 1501u);
  const ViewCsv csv = view_read_csv(d / "run.csv");
  EXPECT_EQ(data["runs"][0]["samples"]["t"][k - 1].get<double>(), csv.at(csv.rows.size() - 1, "t"));
  EXPECT_NEAR(csv.at(csv.rows.size() - 1, "t"), 30.0, 1e-6);
  if (::access(kViewChromium, X_OK) == 0) {
    const nlohmann::json state = view_browser_state(d / "run.html", "t=15", d / "profile");
    ASSERT_TRUE(state.is_object());
    EXPECT_NEAR(state["panes"][0]["t"].get<double>(), 15.0, 30.0 / 1400);
  }
  fs::remove_all(d);
}

TEST(ViewReproduce, IndexHoldsEveryScenarioAndTheFig6Pairs) {
#if defined(SPACEDYN_TEST_SANITIZED)
  GTEST_SKIP() << "the full reproduction is checked in the Release build";
#endif
  const fs::path d = view_fresh_dir("reproduce");
  ProcessOptions o;
  o.timeout_s = 600;
  const ProcessResult r = view_tool({"reproduce", "--out", d.string(), "--no-plots"}, o);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = view_slurp(d / "index.html");
  const nlohmann::json data = view_data_block(html);
  ASSERT_TRUE(data.is_object());
  const std::vector<std::string> names = {"fig1_pinv",      "fig2_sc_pinv",    "fig3_sc_nsm_q1",
                                          "fig4_sc_nsm_q2", "fig5_sc_pinv_q2", "dls_q1"};
  ASSERT_EQ(data["runs"].size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const nlohmann::json& run = data["runs"][i];
    EXPECT_EQ(run["name"], names[i]);
    const ViewCsv csv = view_read_csv(d / (names[i] + ".csv"));
    const nlohmann::json& s = run["samples"];
    EXPECT_LE(s["t"].size(), 601u);
    for (std::size_t k = 0; k < s["t"].size(); k += 37) {
      const long row = csv.row_at(s["t"][k].get<double>());
      ASSERT_GE(row, 0) << names[i] << " " << k;
      EXPECT_NEAR(s["end"][k][0].get<double>(), csv.at(static_cast<std::size_t>(row), "pe_x"),
                  1e-12);
      EXPECT_NEAR(s["end"][k][2].get<double>(), csv.at(static_cast<std::size_t>(row), "pe_z"),
                  1e-12);
    }
    // the paper's command: S_v = (-1, 0, -1) / sqrt(2)
    EXPECT_NEAR(run["command"]["direction"][0].get<double>(), -std::sqrt(0.5), 1e-15);
  }
  EXPECT_EQ(data["pairs"], nlohmann::json::parse(R"([["fig2_sc_pinv", "fig3_sc_nsm_q1"],
                                                     ["fig5_sc_pinv_q2", "fig4_sc_nsm_q2"]])"));
  // the second pair side by side in the browser: both runs at one time, each as its CSV
  if (::access(kViewChromium, X_OK) == 0) {
    const nlohmann::json state =
        view_browser_state(d / "index.html", "pair=1&t=3", d / "chromium-profile");
    ASSERT_TRUE(state.is_object()) << state;
    ASSERT_EQ(state["panes"].size(), 2u);
    for (int p = 0; p < 2; ++p) {
      const nlohmann::json& pane = state["panes"][p];
      const std::string name = p == 0 ? "fig5_sc_pinv_q2" : "fig4_sc_nsm_q2";
      EXPECT_EQ(pane["run"], name);
      EXPECT_LE(pane["t"].get<double>(), 3.0);
      EXPECT_GT(pane["t"].get<double>(), 2.9);
      const ViewCsv csv = view_read_csv(d / (name + ".csv"));
      const long row = csv.row_at(pane["t"].get<double>());
      ASSERT_GE(row, 0);
      const char* pe[] = {"pe_x", "pe_y", "pe_z"};
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(pane["end_point"][c].get<double>(),
                    csv.at(static_cast<std::size_t>(row), pe[c]), 1e-9);
    }
  }
  fs::remove_all(d);
}

}  // namespace
