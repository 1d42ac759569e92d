#include "neuroshard/hw/synapse_memory.hpp"

namespace neuroshard::hw {

namespace {

std::int64_t round_up(std::int64_t bits, std::int64_t word) { return (bits + word - 1) / word * word; }

// n synapses of `bits` each in as few full blocks as possible.
AxonStorage blocks_of(std::int64_t n, std::int64_t bits, const SynapseEncoding& e) {
  AxonStorage s;
  while (n > 0) {
    const std::int64_t in_block = n < e.block_max_synapses ? n : e.block_max_synapses;
    s.bits += round_up(e.block_header_bits + in_block * bits, e.word_bits);
    ++s.blocks;
    n -= in_block;
  }
  return s;
}

}  // namespace

std::int64_t synapse_bits(const SynapseFormat& f, const SynapseEncoding& e) {
  return f.weight_bits + (f.mixed_sign ? 1 : 0) + (f.delays ? e.delay_bits : 0) + (f.plastic ? e.learning_tag_bits : 0);
}

AxonStorage axon_storage(std::span<const Index> targets, const SynapseFormat& format, const SynapseEncoding& e) {
  const std::int64_t bits = synapse_bits(format, e);
  AxonStorage dense;
  for (std::size_t first = 0; first < targets.size();) {
    std::size_t last = first + 1;
    while (last < targets.size() && targets[last] == targets[last - 1] + 1) ++last;
    const AxonStorage run = blocks_of(std::int64_t(last - first), bits, e);
    dense.bits += run.bits;
    dense.blocks += run.blocks;
    first = last;
  }
  AxonStorage sparse = blocks_of(std::int64_t(targets.size()), bits + e.sparse_index_bits, e);
  sparse.sparse = true;
  return sparse.bits < dense.bits ? sparse : dense;
}

}  // namespace neuroshard::hw
