// "Did you mean" suggestions for names in error messages.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace plexus::graph {

std::size_t EditDistance(std::string_view a, std::string_view b);
// Up to `max_results` candidates closest to `name`, nearest first, leaving out those too far to
// be a plausible typo.
std::vector<std::string> NearestNames(std::string_view name,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_results = 3);

}  // namespace plexus::graph
