#pragma once
/// \file
/// Definitions of partrace/io/option_parser.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/option_parser.hpp>

namespace partrace::io {

PARTRACE_DECL void OptionParser::add_flag(std::string name, std::string help, bool* value) {
  Option option;
  option.name = std::move(name);
  option.help = std::move(help);
  option.flag = value;
  register_option(std::move(option));
}

PARTRACE_DECL void OptionParser::set_positionals(std::string synopsis, std::string help, std::vector<std::string>* values,
                                                 std::size_t min_count, std::size_t max_count) {
  positional_synopsis_ = std::move(synopsis);
  positional_help_ = std::move(help);
  positionals_ = values;
  positional_min_ = min_count;
  positional_max_ = max_count;
}

PARTRACE_DECL ParseResult OptionParser::parse(int argc, const char* const* argv) {
  std::size_t positional_count = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string_view argument(argv[i]);
    if (argument == "--help" || argument == "-h") return {ParseStatus::help, std::string(argument), {}};
    if (!argument.starts_with("-") && positionals_ != nullptr) {
      if (positional_count == positional_max_) {
        return usage_error(std::string(argument), "too many arguments: \"" + std::string(argument) + "\"");
      }
      positionals_->emplace_back(argument);
      ++positional_count;
      continue;
    }
    const std::size_t equals = argument.find('=');
    const std::string name(argument.substr(0, equals));
    Option* option = find(name);
    if (!argument.starts_with("--") || option == nullptr) {
      return usage_error(name, argument.starts_with("-") ? "unknown option " + name : "unexpected argument \"" + name + "\"");
    }
    if (option->flag != nullptr) {
      if (equals != std::string_view::npos) return usage_error(name, name + " takes no value");
      *option->flag = true;
      continue;
    }
    std::string_view text;
    if (equals != std::string_view::npos) {
      text = argument.substr(equals + 1);
    } else if (i + 1 < argc) {
      text = argv[++i];
    } else {
      return usage_error(name, name + " needs a value " + option->placeholder);
    }
    if (const std::optional<std::string> problem = option->read(text)) {
      return usage_error(name, name + ": " + *problem + ", got \"" + std::string(text) + "\"");
    }
    option->given_text = std::string(text);
  }
  if (positionals_ != nullptr && positional_count < positional_min_) {
    return usage_error(positional_synopsis_, "expected " + positional_synopsis_);
  }
  return {};
}

PARTRACE_DECL ParseResult OptionParser::usage_error(std::string option, std::string message) const {
  return {ParseStatus::usage_error, std::move(option), std::move(message)};
}

PARTRACE_DECL std::vector<std::pair<std::string, std::string>> OptionParser::values() const {
  std::vector<std::pair<std::string, std::string>> values;
  for (const Option& option : options_list_) {
    if (option.flag != nullptr) {
      values.emplace_back(option.name, *option.flag ? "true" : "false");
    } else {
      values.emplace_back(option.name, option.given_text.value_or(option.default_text));
    }
  }
  return values;
}

PARTRACE_DECL std::string OptionParser::usage() const {
  std::ostringstream text;
  text << "usage: " << program_ << " [options]" << (positional_synopsis_.empty() ? "" : " " + positional_synopsis_) << "\n"
       << summary_ << "\n\n";
  auto write_line = [&](const std::string& synopsis, const std::string& help) {
    constexpr std::size_t help_column = 25;
    std::string left = "  " + synopsis;
    left.resize(std::max(left.size() + 1, help_column), ' ');
    text << left << help << "\n";
  };
  if (!positional_synopsis_.empty()) {
    text << "arguments:\n";
    write_line(positional_synopsis_, positional_help_);
    text << "\n";
  }
  text << "options:\n";
  for (const Option& option : options_list_) {
    write_line(option.name + (option.placeholder.empty() ? "" : " " + option.placeholder),
               option.help + (option.default_text.empty() ? "" : " (default " + option.default_text + ")"));
  }
  write_line("--help", "print this and exit");
  return text.str();
}

PARTRACE_DECL std::optional<int> OptionParser::handle(const ParseResult& result, std::ostream& out, std::ostream& errors) const {
  switch (result.status) {
    case ParseStatus::run:
      return std::nullopt;
    case ParseStatus::help:
      out << usage();
      break;
    case ParseStatus::usage_error:
      errors << program_ << ": " << result.message << "\n\n" << usage();
      break;
  }
  return result.exit_status();
}

PARTRACE_DECL void OptionParser::add(std::string name, std::string placeholder, std::string help, std::string default_text,
                                     std::function<std::optional<std::string>(std::string_view)> read) {
  Option option;
  option.name = std::move(name);
  option.placeholder = std::move(placeholder);
  option.help = std::move(help);
  option.default_text = std::move(default_text);
  option.read = std::move(read);
  register_option(std::move(option));
}

PARTRACE_DECL std::string OptionParser::range_text(const ValueRange& range) {
  if (range.max == std::numeric_limits<double>::infinity()) return "expected at least " + value_text(range.min);
  if (range.min == -std::numeric_limits<double>::infinity()) return "expected at most " + value_text(range.max);
  return "expected a value from " + value_text(range.min) + " to " + value_text(range.max);
}

PARTRACE_DECL void OptionParser::register_option(Option option) {
  if (!option.name.starts_with("--") || option.name.size() < 3 || option.name.find('=') != std::string::npos) {
    throw std::invalid_argument("OptionParser: option name \"" + option.name + "\" must look like --name");
  }
  if (option.name == "--help" || find(option.name) != nullptr) {
    throw std::invalid_argument("OptionParser: option " + option.name + " is registered twice");
  }
  options_list_.push_back(std::move(option));
}

PARTRACE_DECL OptionParser::Option* OptionParser::find(const std::string& name) {
  for (Option& option : options_list_) {
    if (option.name == name) return &option;
  }
  return nullptr;
}

}  // namespace partrace::io
