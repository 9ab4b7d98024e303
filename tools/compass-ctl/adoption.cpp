#include "tools/compass-ctl/adoption.hpp"

#include "tools/compass-ctl/ctl_words.hpp"
#include "tools/compass-ctl/view_text.hpp"

namespace cgw::ctl {

namespace {

std::string storage_words() {
  return "not adopted: " + reason_words(can::Reason::storage_failed, std::nullopt, false) +
         "; the previous calibration stays applied";
}

}  // namespace

Adoption adoption_of(const GatewayView& v) {
  if (v.result && v.result->active) return Adoption::adopted;
  if (v.status && v.status->reason == can::Reason::storage_failed) return Adoption::storage_failed;
  return Adoption::pending;
}

std::string render_adoption(Adoption a, const GatewayView& v) {
  switch (a) {
    case Adoption::adopted:
      return render_result(*v.result, std::nullopt) +
             "adopted: the mount monitor's estimate is applied and stored (`compass-ctl revert` "
             "goes back to the calibration it replaced)\n";
    case Adoption::storage_failed:
      return storage_words() + "\n";
    case Adoption::pending:
      break;
  }
  return {};
}

std::vector<nlohmann::ordered_json> adoption_events(Adoption a, const GatewayView& v) {
  switch (a) {
    case Adoption::adopted: {
      const nlohmann::ordered_json result = result_json(*v.result, std::nullopt);
      return {result,
              {{"event", "adopted"},
               {"alpha_deg", result["alpha_deg"]},
               {"beta_deg", result["beta_deg"]}}};
    }
    case Adoption::storage_failed:
      return {{{"event", "error"}, {"words", storage_words()}}};
    case Adoption::pending:
      break;
  }
  return {};
}

}  // namespace cgw::ctl
