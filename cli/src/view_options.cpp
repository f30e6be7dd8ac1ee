#include "view_options.hpp"

#include "usage_error.hpp"

namespace crisp::cli {

void addViewOptions(CLI::App& command, std::string& view, bool& view_control) {
  auto* option = command.add_option(
      "--view", view,
      "Live view in a browser at [ADDRESS:]PORT (default address 127.0.0.1; the URL is printed)");
  option->type_name("[ADDRESS:]PORT");
  command
      .add_flag("--view-control", view_control,
                "Let the view's page change parameters and stop the run (default: read only)")
      ->needs(option);
}

session::ViewChoice viewChoice(const std::string& view, bool view_control) {
  session::ViewChoice choice;
  try {
    choice.address = view::parseViewAddress(view);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--view: ") + e.what());
  }
  choice.control = view_control;
  return choice;
}

}  // namespace crisp::cli
