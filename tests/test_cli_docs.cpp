// docs/cli.md against the tool itself: `spacedyn --help` and, for every command it lists,
// `spacedyn COMMAND --help` must appear verbatim as a fenced block of docs/cli.md under the
// heading "### `spacedyn COMMAND --help`", and no heading may name a command that is gone.
// scripts/update-cli-doc.sh regenerates those blocks from the built binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "process_runner.hpp"
#include "spacedyn/version.hpp"

namespace {

struct Outcome {
  int status = -1;
  std::string out, err;
};

// `spacedyn args...` in process (the code path of the binary's main).
Outcome run_cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  Outcome r;
  r.status = spacedyn::cli::run(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// Standard output, error and exit status of the built binary run with one argument
// (tests/process_runner.hpp: an argv, no shell).
Outcome run_binary(const std::string& arg) {
  const spacedyn::test::ProcessResult p = spacedyn::test::run_process({SPACEDYN_CLI_PATH, arg});
  Outcome r;
  r.status = p.status;
  r.out = p.out;
  r.err = p.err;
  return r;
}

// The lines of a text, without their newlines.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// True if `word` is a non-empty run of letters, digits, '_' and '-'.
bool is_name(const std::string& word) {
  return !word.empty() && std::all_of(word.begin(), word.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '_' || c == '-';
  });
}

// The X of a heading "### `spacedyn X --help`", or "" for any other line.
std::string section_command(const std::string& line) {
  const std::string head = "### `spacedyn ", tail = " --help`";
  if (line.size() <= head.size() + tail.size() || line.rfind(head, 0) != 0 ||
      line.compare(line.size() - tail.size(), tail.size(), tail) != 0)
    return "";
  const std::string name = line.substr(head.size(), line.size() - head.size() - tail.size());
  return is_name(name) ? name : "";
}

// Command names of the "commands:" section of `spacedyn --help`: the first word of each
// indented line up to the next blank line.
std::vector<std::string> listed_commands(const std::string& help) {
  std::vector<std::string> commands;
  bool in_section = false;
  for (const std::string& line : lines_of(help)) {
    if (!in_section) {
      in_section = line == "commands:";
      continue;
    }
    if (line.empty()) break;
    // "  NAME  description": two spaces, then the name up to the next space
    if (line.rfind("  ", 0) != 0) continue;
    const std::string name = line.substr(2, line.find(' ', 2) - 2);
    if (is_name(name)) commands.push_back(name);
  }
  return commands;
}

// docs/cli.md: its fenced blocks (content with a final newline) by the heading above them.
struct CliDoc {
  std::vector<std::pair<std::string, std::string>> blocks;  // (last heading, block text)
  std::vector<std::string> headings;
};

CliDoc read_cli_doc() {
  std::ifstream in(std::string(SPACEDYN_SOURCE_DIR) + "/docs/cli.md");
  EXPECT_TRUE(in.good()) << "cannot read docs/cli.md";
  CliDoc doc;
  std::string heading, block;
  bool in_block = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) {
      if (in_block) doc.blocks.emplace_back(heading, block);
      in_block = !in_block;
      block.clear();
    } else if (in_block) {
      block += line + "\n";
    } else if (line.rfind("#", 0) == 0) {
      heading = line;
      doc.headings.push_back(line);
    }
  }
  EXPECT_FALSE(in_block) << "docs/cli.md: unterminated fenced block";
  return doc;
}

// The text of the block under `heading`, or "<missing>".
std::string block_under(const CliDoc& doc, const std::string& heading) {
  for (const auto& [h, text] : doc.blocks)
    if (h == heading) return text;
  return "<missing>";
}

const char* kUpdate = " (regenerate with scripts/update-cli-doc.sh build/apps/spacedyn)";

TEST(CliDocs, TopLevelHelpIsDocumentedVerbatim) {
  const Outcome help = run_cli({"--help"});
  ASSERT_EQ(help.status, 0);
  EXPECT_EQ(block_under(read_cli_doc(), "### `spacedyn --help`"), help.out) << kUpdate;
}

TEST(CliDocs, EveryCommandHelpIsDocumentedVerbatim) {
  const std::vector<std::string> commands = listed_commands(run_cli({"--help"}).out);
  // The parser must find the commands that exist (else this test would check nothing).
  ASSERT_GE(commands.size(), 3u);
  EXPECT_NE(std::find(commands.begin(), commands.end(), "eval"), commands.end());
  const CliDoc doc = read_cli_doc();
  for (const std::string& command : commands) {
    SCOPED_TRACE(command);
    const Outcome help = run_cli({command, "--help"});
    EXPECT_EQ(help.status, 0);
    EXPECT_EQ(help.err, "");
    EXPECT_NE(help.out.find("usage: spacedyn " + command), std::string::npos) << help.out;
    EXPECT_EQ(block_under(doc, "### `spacedyn " + command + " --help`"), help.out) << kUpdate;
  }
}

TEST(CliDocs, NoSectionForAMissingCommand) {
  const std::vector<std::string> commands = listed_commands(run_cli({"--help"}).out);
  const std::set<std::string> known(commands.begin(), commands.end());
  int sections = 0;
  for (const std::string& heading : read_cli_doc().headings) {
    const std::string command = section_command(heading);
    if (command.empty()) continue;
    ++sections;
    EXPECT_EQ(known.count(command), 1u)
        << heading << ": not a command of spacedyn --help" << kUpdate;
  }
  EXPECT_EQ(sections, static_cast<int>(commands.size()));
}

TEST(CliDocs, VersionPrintsTheProjectVersion) {
  const std::string expected = std::string("spacedyn ") + SPACEDYN_VERSION_STRING + "\n";
  // MAJOR.MINOR.PATCH, as configured from the CMake project version
  EXPECT_EQ(std::string(SPACEDYN_VERSION_STRING), std::to_string(SPACEDYN_VERSION_MAJOR) + "." +
                                                      std::to_string(SPACEDYN_VERSION_MINOR) + "." +
                                                      std::to_string(SPACEDYN_VERSION_PATCH));
  for (const char* option : {"--version", "-V"}) {
    const Outcome in_process = run_cli({option});
    EXPECT_EQ(in_process.status, 0) << option;
    EXPECT_EQ(in_process.out, expected) << option;
    const Outcome binary = run_binary(option);
    EXPECT_EQ(binary.status, 0) << option;
    EXPECT_EQ(binary.out, expected) << option;
  }
}

}  // namespace
