// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/table_options.h"

namespace pencilvox::cli {

std::string TableOption::value_or_default() const {
  if (given()) return value;
  return spec->default_value.value_or("");
}

TableOption& add_table_option(CLI::App* sub, std::deque<TableOption>& options, const std::string& name,
                              const std::vector<std::string>& aliases) {
  TableOption& t = options.emplace_back();
  t.spec = &render_option(name);
  const RenderOption& o = *t.spec;
  std::string names = "--" + o.name;
  for (const auto& a : aliases) names += "," + a;
  std::string help = o.help;
  if (o.default_value) help += " (default " + *o.default_value + ")";
  if (o.type == "flag") {
    t.option = sub->add_flag(names, t.flag, help);
    return t;
  }
  t.option = sub->add_option(names, t.value, help);
  if (!o.metavar.empty()) t.option->type_name(o.metavar);
  else if (o.type == "choice") t.option->type_name("{" + CLI::detail::join(o.choices, ",") + "}");
  else t.option->type_name(o.type == "int" ? "INT" : o.type == "float" ? "FLOAT" : "TEXT");
  const RenderOption* spec = t.spec;
  t.option->check(CLI::Validator(
      [spec](std::string& text) { return check_render_option_value(*spec, text); },
      ""));
  return t;
}

std::vector<std::string> forwarded_arguments(const std::deque<TableOption>& options) {
  std::vector<std::string> out;
  for (const auto& t : options) {
    if (!t.given()) continue;
    out.push_back("--" + t.spec->name);
    if (t.spec->type != "flag") out.push_back(t.value);
  }
  return out;
}

}  // namespace pencilvox::cli
