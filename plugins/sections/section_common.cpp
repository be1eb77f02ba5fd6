#include "plugins/sections/section_common.hpp"

namespace peribeam::sections {

void fail_at(const ParamSet& p, const std::string& dotted, const std::string& message) {
  const ParamSet* at = &p;
  std::string rest = dotted;
  while (true) {
    const auto dot = rest.find('.');
    if (dot == std::string::npos) break;
    const std::string head = rest.substr(0, dot);
    auto it = at->values.find(head);
    if (it == at->values.end()) break;
    const auto* nested = std::get_if<std::shared_ptr<ParamSet>>(&it->second);
    if (!nested || !*nested) break;
    at = nested->get();
    rest = rest.substr(dot + 1);
  }
  at->fail(at->values.count(rest) ? rest : "", message);
}

}  // namespace peribeam::sections
