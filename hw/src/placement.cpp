#include "neuroshard/hw/placement.hpp"

#include <algorithm>
#include <numeric>
#include <cstdint>

namespace neuroshard::hw {

CoreLocation location_of_slot(std::int64_t chip, std::int64_t slot, const ChipLayout& l, bool serpentine) {
  const std::int64_t tile = slot / l.cores_per_tile;
  const std::int64_t ty = tile / l.tiles_x;
  std::int64_t tx = tile % l.tiles_x;
  if (serpentine && ty % 2 == 1) tx = l.tiles_x - 1 - tx;  // consecutive slots stay neighbours row to row
  const std::int64_t cx = chip % l.chips_per_row, cy = chip / l.chips_per_row;
  return {chip, slot, cx * l.tiles_x + tx, cy * l.tiles_y + ty, cx, cy};
}

CoreLocation host_location() { return {0, -1, 0, 0, 0, 0}; }

MeshRoute route(const CoreLocation& from, const CoreLocation& to) {
  MeshRoute r;
  r.east_west = std::abs(from.tile_x - to.tile_x);
  r.north_south = std::abs(from.tile_y - to.tile_y);
  r.same_tile = r.east_west == 0 && r.north_south == 0;
  r.chip_crossings = std::abs(from.chip_x - to.chip_x) + std::abs(from.chip_y - to.chip_y);
  return r;
}

std::vector<std::vector<std::int64_t>> core_traffic(std::span<const NetworkGraph> graphs, const Allocation& a) {
  const std::size_t n = a.cores.size();
  std::vector<std::vector<std::int64_t>> traffic(n, std::vector<std::int64_t>(n, 0));
  std::vector<std::size_t> last_source(n, SIZE_MAX);  // per destination core: the last source counted
  for (std::size_t pi = 0; pi < graphs.size(); ++pi) {
    const auto& g = graphs[pi];
    const auto& core_of = a.partitions[pi].core_of;
    for (const auto& group : g.groups) {
      if (g.populations[group.source].external) continue;
      std::fill(last_source.begin(), last_source.end(), SIZE_MAX);
      for (std::size_t s = 0; s + 1 < group.row_offsets.size(); ++s) {
        const auto from = std::size_t(core_of[group.source][s]);
        for (std::uint32_t k = group.row_offsets[s]; k < group.row_offsets[s + 1]; ++k) {
          const auto to = std::size_t(core_of[group.target][group.targets[k]]);
          if (last_source[to] == s) continue;
          last_source[to] = s;
          ++traffic[from][to];
        }
      }
    }
  }
  return traffic;
}

namespace {

// Orders the cores of one chip so that each next core is the one exchanging the most spikes
// with those already placed: along the serpentine, heavy talkers end up close.
std::vector<std::size_t> chain_order(std::vector<std::size_t> members, const std::vector<std::vector<std::int64_t>>& t) {
  const auto mutual = [&](std::size_t a, std::size_t b) { return t[a][b] + t[b][a]; };
  std::vector<std::size_t> order;
  if (members.empty()) return order;
  std::size_t first = 0;
  std::int64_t best = -1;
  for (std::size_t i = 0; i < members.size(); ++i) {
    std::int64_t total = 0;
    for (std::size_t j : members) total += mutual(members[i], j);
    if (total > best) best = total, first = i;
  }
  order.push_back(members[first]);
  members.erase(members.begin() + std::ptrdiff_t(first));
  std::vector<std::int64_t> to_placed(members.size(), 0);
  while (!members.empty()) {
    for (std::size_t i = 0; i < members.size(); ++i) to_placed[i] += mutual(members[i], order.back());
    const auto pick = std::size_t(std::max_element(to_placed.begin(), to_placed.begin() + std::ptrdiff_t(members.size())) -
                                  to_placed.begin());
    order.push_back(members[pick]);
    members.erase(members.begin() + std::ptrdiff_t(pick));
    to_placed.erase(to_placed.begin() + std::ptrdiff_t(pick));
  }
  return order;
}

}  // namespace

void place(Allocation& a, std::span<const NetworkGraph> graphs, PlacementStrategy strategy) {
  const std::int64_t per_chip = a.layout.cores_per_chip;
  if (strategy == PlacementStrategy::Greedy) {
    for (std::size_t i = 0; i < a.cores.size(); ++i)
      a.cores[i].location = location_of_slot(std::int64_t(i) / per_chip, std::int64_t(i) % per_chip, a.layout, false);
  } else {
    // First-fit decreasing of whole partitions onto chips; a partition larger than a chip gets its own chips.
    std::vector<std::vector<std::size_t>> cores_of(a.partitions.size());
    for (std::size_t i = 0; i < a.cores.size(); ++i) cores_of[a.cores[i].partition].push_back(i);
    std::vector<std::size_t> by_size(a.partitions.size());
    std::iota(by_size.begin(), by_size.end(), 0);
    std::stable_sort(by_size.begin(), by_size.end(), [&](auto x, auto y) { return cores_of[x].size() > cores_of[y].size(); });
    std::vector<std::vector<std::size_t>> chips;
    for (std::size_t p : by_size) {
      const auto& cores = cores_of[p];
      if (std::int64_t(cores.size()) > per_chip) {
        for (std::size_t k = 0; k < cores.size(); k += std::size_t(per_chip))
          chips.emplace_back(cores.begin() + std::ptrdiff_t(k),
                             cores.begin() + std::ptrdiff_t(std::min(cores.size(), k + std::size_t(per_chip))));
        continue;
      }
      auto fits = std::find_if(chips.begin(), chips.end(),
                               [&](const auto& c) { return std::int64_t(c.size() + cores.size()) <= per_chip; });
      if (fits == chips.end()) fits = chips.insert(chips.end(), std::vector<std::size_t>{});
      fits->insert(fits->end(), cores.begin(), cores.end());
    }
    const auto traffic = core_traffic(graphs, a);
    for (std::size_t chip = 0; chip < chips.size(); ++chip) {
      const auto order = chain_order(chips[chip], traffic);
      for (std::size_t slot = 0; slot < order.size(); ++slot)
        a.cores[order[slot]].location = location_of_slot(std::int64_t(chip), std::int64_t(slot), a.layout, true);
    }
  }
  a.chips = 0;
  for (auto& pa : a.partitions) pa.chips.clear();
  for (const auto& c : a.cores) {
    a.chips = std::max(a.chips, c.location.chip + 1);
    auto& chips = a.partitions[c.partition].chips;
    if (std::find(chips.begin(), chips.end(), c.location.chip) == chips.end()) chips.push_back(c.location.chip);
  }
  for (auto& pa : a.partitions) std::sort(pa.chips.begin(), pa.chips.end());
}

}  // namespace neuroshard::hw
