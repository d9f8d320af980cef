// headclone completion bash: a bash completion script made from the command line definition
// itself (the subcommands, their flags, which flags take a value and the choices CLI::IsMember
// checks), so that it cannot go stale. The build writes it to build/completions/headclone and
// `cmake --install` puts it in share/bash-completion/completions (docs/cli.md).
#include <iostream>
#include <sstream>

#include "cli/command.h"

namespace headclone::cli {

namespace {

std::string Join(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : " ") + w;
  return out;
}

// An option's names as typed: -o --out.
std::vector<std::string> FlagNames(const CLI::Option& o) {
  std::vector<std::string> names;
  for (const std::string& s : o.get_snames()) names.push_back("-" + s);
  for (const std::string& l : o.get_lnames()) names.push_back("--" + l);
  return names;
}

// The choices of an option checked with CLI::IsMember: its type name ends in ":{a,b,c}".
std::vector<std::string> Choices(const CLI::Option& o) {
  const std::string type = o.get_type_name();
  const size_t open = type.rfind(":{");
  if (open == std::string::npos || type.back() != '}') return {};
  std::vector<std::string> choices;
  std::stringstream list(type.substr(open + 2, type.size() - open - 3));
  for (std::string c; std::getline(list, c, ',');) choices.push_back(c);
  return choices;
}

// The bash command that fills COMPREPLY for a value of `o`: its choices, file names for text
// (the values that are paths), nothing for numbers.
std::string ValueCompletion(const CLI::Option& o) {
  if (const std::vector<std::string> choices = Choices(o); !choices.empty())
    return "_headclone_words \"" + Join(choices) + "\"";
  if (o.get_type_name().starts_with("TEXT")) return "_headclone_files";
  return ":";
}

// The global flags that also work after a subcommand (main.cc's fallthrough): all of the app's
// flags but --help and --version.
std::vector<std::string> GlobalFlags(const CLI::App& app) {
  std::vector<std::string> flags;
  for (const CLI::Option* o : app.get_options()) {
    if (o == app.get_help_ptr() || o == app.get_version_ptr() || !o->nonpositional()) continue;
    for (const std::string& n : FlagNames(*o)) flags.push_back(n);
  }
  return flags;
}

// The case branch of one subcommand: the words after a flag that takes a value, then its flags
// (and the global ones) after a dash, else its positionals' choices or file names.
void WriteSubcommandCase(const CLI::App& sub, std::ostream& out) {
  std::vector<std::string> flags;
  std::string positional = "_headclone_files";
  std::ostringstream values;
  for (const CLI::Option* o : sub.get_options()) {
    if (!o->nonpositional()) {
      if (const std::vector<std::string> c = Choices(*o); !c.empty())
        positional = "_headclone_words \"" + Join(c) + "\"";
      continue;
    }
    const std::vector<std::string> names = FlagNames(*o);
    flags.insert(flags.end(), names.begin(), names.end());
    if (o->get_items_expected_max() == 0) continue;  // a flag without a value
    std::string pattern;
    for (const std::string& n : names) pattern += (pattern.empty() ? "" : "|") + n;
    values << "        " << pattern << ") " << ValueCompletion(*o) << "; return ;;\n";
  }
  out << "    " << sub.get_name() << ")\n";
  if (!values.str().empty()) out << "      case $prev in\n" << values.str() << "      esac\n";
  out << "      if [[ $cur == -* ]]; then _headclone_words \"$global " << Join(flags) << "\"\n"
      << "      else " << positional << "; fi ;;\n";
}

void WriteBashCompletion(const CLI::App& app, std::ostream& out) {
  std::vector<std::string> names, top;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  for (const CLI::Option* o : app.get_options())
    for (const std::string& n : FlagNames(*o)) top.push_back(n);
  out << "# bash completion for headclone, written by `headclone completion bash` from its "
         "command\n"
         "# line definition (docs/cli.md). Source it, or install it as\n"
         "# share/bash-completion/completions/headclone (cmake --install does).\n"
         "_headclone_words() { mapfile -t COMPREPLY < <(compgen -W \"$1\" -- \"$cur\"); }\n"
         "_headclone_files() {\n"
         "  compopt -o filenames 2> /dev/null\n"
         "  mapfile -t COMPREPLY < <(compgen -f -- \"$cur\")\n"
         "}\n"
         "_headclone() {\n"
         "  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD - 1]} sub= i\n"
         "  # The subcommand is the first word that is not a flag: the global flags take no "
         "value.\n"
         "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
         "    if [[ ${COMP_WORDS[i]} != -* ]]; then sub=${COMP_WORDS[i]}; break; fi\n"
         "  done\n"
      << "  local global=\"" << Join(GlobalFlags(app)) << "\"\n"
      << "  COMPREPLY=()\n  case $sub in\n"
      << "    \"\")\n"
      << "      if [[ $cur == -* ]]; then _headclone_words \"" << Join(top) << "\"\n"
      << "      else _headclone_words \"" << Join(names) << "\"; fi ;;\n";
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    WriteSubcommandCase(*sub, out);
  out << "  esac\n}\ncomplete -F _headclone headclone\n";
}

struct CompletionArgs {
  std::string shell;
};

}  // namespace

void RegisterCompletion(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<CompletionArgs>();
  CLI::App* cmd = app.add_subcommand(
      "completion", "Print a shell completion script for headclone's subcommands and flags");
  cmd->footer(
      "Example:\n  source <(headclone completion bash)\n\n"
      "The script completes the subcommands, each one's flags, the choices of flags such as\n"
      "--view and file names. `cmake --install` installs it as\n"
      "share/bash-completion/completions/headclone, where bash-completion finds it.");
  cmd->add_option("shell", args->shell, "The shell")->required()->check(CLI::IsMember({"bash"}));
  cmd->callback([&app, &ctx, args]() {  // args: the option writes into it
    ctx.run = [&app]() {
      WriteBashCompletion(app, std::cout);
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
