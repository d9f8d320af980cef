// `headclone completion bash`: the script sourced in bash completes what the binary parses.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "support/fixtures.h"

namespace headclone {
namespace {

// The words bash offers for the command line `line` (completed at its end) with the script
// `headclone completion bash` prints.
std::set<std::string> Complete(const std::string& line) {
  static const testing::CommandResult script = testing::RunHeadclone("completion bash");
  EXPECT_EQ(script.code, 0);
  testing::TempDir dir;
  testing::WriteText(dir.path("headclone.bash"), script.out);
  testing::WriteText(dir.path("complete.sh"), "source '" + dir.path("headclone.bash") +
                                                  "'\n"
                                                  "read -ra COMP_WORDS <<< \"$1\"\n"
                                                  "[[ $1 == *' ' ]] && COMP_WORDS+=('')\n"
                                                  "COMP_CWORD=$((${#COMP_WORDS[@]} - 1))\n"
                                                  "_headclone\n"
                                                  "printf '%s\\n' \"${COMPREPLY[@]}\"\n");
  const testing::CommandResult r =
      testing::RunCommand("bash '" + dir.path("complete.sh") + "' '" + line + "'");
  EXPECT_EQ(r.code, 0) << r.out;
  std::set<std::string> words;
  std::istringstream lines(r.out);
  for (std::string w; std::getline(lines, w);)
    if (!w.empty()) words.insert(w);
  return words;
}

// The flags `headclone SUB --help` lists (the words starting with "--" or "-x,").
std::set<std::string> HelpFlags(const std::string& sub) {
  const testing::CommandResult help = testing::RunHeadclone(sub + " --help");
  std::set<std::string> flags;
  std::istringstream lines(help.out);
  for (std::string line; std::getline(lines, line);) {
    if (!line.starts_with("  -")) continue;
    std::istringstream words(line.substr(2));
    std::string names;
    words >> names;  // "-o,--out" or "--fap"
    std::istringstream list(names);
    for (std::string n; std::getline(list, n, ',');) flags.insert(n);
  }
  return flags;
}

TEST(Completion, OffersEverySubcommandAfterTheProgramName) {
  const std::set<std::string> want = {"info", "convert", "render", "photos", "demo", "animate",
                                      "view", "edit",    "scan",   "batch",  "web",  "completion"};
  EXPECT_EQ(Complete("headclone "), want);
  EXPECT_EQ(Complete("headclone --json "), want);
  EXPECT_EQ(Complete("headclone ph"), std::set<std::string>{"photos"});
  const std::set<std::string> global = Complete("headclone -");
  for (const char* flag : {"--json", "--quiet", "-q", "--verbose", "-v", "--help", "--version"})
    EXPECT_EQ(global.count(flag), 1u) << flag;
}

TEST(Completion, OffersEachSubcommandsFlagsAsItsHelpListsThem) {
  for (const char* sub : {"photos", "animate", "batch", "scan", "web", "convert"}) {
    std::set<std::string> want;
    for (const std::string& f : HelpFlags(sub))
      if (f.starts_with("--")) want.insert(f);
    ASSERT_GT(want.size(), 1u) << sub;
    for (const char* global : {"--json", "--quiet", "--verbose"}) want.insert(global);
    EXPECT_EQ(Complete(std::string("headclone ") + sub + " --"), want) << sub;
  }
  const std::set<std::string> photos = Complete("headclone -q photos --f");
  EXPECT_EQ(photos, (std::set<std::string>{"--front", "--features", "--focal-mm"}));
}

TEST(Completion, OffersAFlagsChoicesAndNoFlagsForItsValue) {
  EXPECT_EQ(Complete("headclone animate head/ --view "),
            (std::set<std::string>{"front", "side", "left", "right", "three-quarter", "back"}));
  EXPECT_EQ(Complete("headclone photos --blendshapes "), (std::set<std::string>{"mpa", "arkit"}));
  EXPECT_EQ(Complete("headclone render x.glb --view th"), std::set<std::string>{"three-quarter"});
  EXPECT_TRUE(Complete("headclone demo --size ").empty());  // a number
  EXPECT_EQ(Complete("headclone completion "), std::set<std::string>{"bash"});
}

TEST(Completion, OffersFileNamesForPathValues) {
  testing::TempDir dir;
  testing::WriteText(dir.path("front_photo.png"), "");
  const std::string prefix = dir.path("front_");
  EXPECT_EQ(Complete("headclone photos --front " + prefix),
            std::set<std::string>{dir.path("front_photo.png")});
  EXPECT_EQ(Complete("headclone info " + prefix),
            std::set<std::string>{dir.path("front_photo.png")});
}

}  // namespace
}  // namespace headclone
