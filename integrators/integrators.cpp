#include "integrators/integrators.hpp"

#include "scene/scene.hpp"

namespace drumdem {

namespace {
template <std::size_t I = 0>
bool pick(const std::string& scheme, AnyIntegrator& out) {
  if constexpr (I < std::variant_size_v<AnyIntegrator>) {
    using Scheme = std::variant_alternative_t<I, AnyIntegrator>;
    if (scheme == Scheme::name) {
      out.template emplace<I>();
      return true;
    }
    return pick<I + 1>(scheme, out);
  } else {
    return false;
  }
}
}  // namespace

std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (names.emplace_back(std::variant_alternative_t<I, AnyIntegrator>::name), ...);
  }
  (std::make_index_sequence<std::variant_size_v<AnyIntegrator>>{});
  return names;
}

AnyIntegrator make_integrator(const std::string& scheme) {
  AnyIntegrator out;
  if (pick(scheme, out)) return out;
  std::string allowed;
  for (const auto& n : integrator_names()) allowed += (allowed.empty() ? "" : "|") + n;
  throw SceneError("integrator.scheme = \"" + scheme + "\" is not a known scheme; allowed: " + allowed);
}

}  // namespace drumdem
