#include "pegnav/train/replay.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <unordered_map>

namespace pegnav::train {

namespace fs = std::filesystem;

namespace {

/// Version 2 adds each transition's oracle costs; version-1 files still load (without them).
constexpr char magic[8] = {'P', 'G', 'N', 'V', 'R', 'P', 'L', '2'};
constexpr char magic_v1[8] = {'P', 'G', 'N', 'V', 'R', 'P', 'L', '1'};
constexpr std::uint64_t no_graph = std::numeric_limits<std::uint64_t>::max();

class Writer {
 public:
  explicit Writer(std::string& out) : out_(out) {}
  template <class T>
  void put(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put_array(const T* p, std::size_t n) {
    if (n > 0) out_.append(reinterpret_cast<const char*>(p), n * sizeof(T));
  }

 private:
  std::string& out_;
};

/// Reads with bounds: every count is checked against the bytes left before anything is
/// allocated, so a corrupt header cannot ask for gigabytes.
class Reader {
 public:
  Reader(const std::string& bytes) : p_(bytes.data()), end_(bytes.data() + bytes.size()) {}
  template <class T>
  bool get(T& v) {
    if (left() < sizeof(T)) return false;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return true;
  }
  template <class T>
  bool get_array(T* out, std::size_t n) {
    if (n > left() / sizeof(T)) return false;
    if (n == 0) return true;  // `out` may be null (an empty vector): memcpy must not see it
    std::memcpy(out, p_, n * sizeof(T));
    p_ += n * sizeof(T);
    return true;
  }
  std::size_t left() const noexcept { return static_cast<std::size_t>(end_ - p_); }

 private:
  const char* p_;
  const char* end_;
};

void write_graph(Writer& w, const PolicyInput& g) {
  w.put(static_cast<std::uint64_t>(g.features.rows()));
  w.put(static_cast<std::uint64_t>(g.features.cols()));
  w.put_array(g.features.data(), static_cast<std::size_t>(g.features.size()));
  w.put(static_cast<std::uint64_t>(g.positions.size()));
  w.put_array(g.positions.data(), g.positions.size());
  w.put(static_cast<std::uint64_t>(g.vertices.size()));
  w.put_array(g.vertices.data(), g.vertices.size());
  w.put(static_cast<std::uint64_t>(g.edges.size()));
  w.put_array(g.edges.data(), g.edges.size());
  w.put(g.robot_index);
  w.put(static_cast<std::uint64_t>(g.action_indices.size()));
  w.put_array(g.action_indices.data(), g.action_indices.size());
}

template <class V>
bool read_vector(Reader& r, V& v) {
  std::uint64_t n = 0;
  if (!r.get(n) || n > r.left() / sizeof(typename V::value_type)) return false;
  v.resize(static_cast<std::size_t>(n));
  return r.get_array(v.data(), v.size());
}

bool read_graph(Reader& r, PolicyInput& g) {
  std::uint64_t rows = 0, cols = 0;
  if (!r.get(rows) || !r.get(cols)) return false;
  if (cols != 0 && rows > r.left() / sizeof(float) / cols) return false;
  g.features.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  return r.get_array(g.features.data(), static_cast<std::size_t>(g.features.size())) &&
         read_vector(r, g.positions) && read_vector(r, g.vertices) && read_vector(r, g.edges) &&
         r.get(g.robot_index) && read_vector(r, g.action_indices);
}

}  // namespace

std::vector<const Transition*> ReplayBuffer::in_order() const {
  std::vector<const Transition*> out;
  out.reserve(data_.size());
  for (std::size_t i = 0; i < data_.size(); ++i)
    out.push_back(&data_[(next_ + i) % data_.size()]);
  return out;
}

std::string encode_transitions(std::span<const Transition* const> transitions) {
  // Graphs by identity: consecutive transitions share one (next of t = state of t + 1).
  std::unordered_map<const PolicyInput*, std::uint64_t> ids;
  std::vector<const PolicyInput*> graphs;
  auto id_of = [&](const std::shared_ptr<const PolicyInput>& g) -> std::uint64_t {
    if (!g) return no_graph;
    auto [it, fresh] = ids.try_emplace(g.get(), graphs.size());
    if (fresh) graphs.push_back(g.get());
    return it->second;
  };
  std::vector<std::array<std::uint64_t, 2>> refs;
  refs.reserve(transitions.size());
  for (const Transition* t : transitions) refs.push_back({id_of(t->state), id_of(t->next)});

  std::string bytes;
  Writer w(bytes);
  w.put_array(magic, sizeof magic);
  w.put(static_cast<std::uint64_t>(graphs.size()));
  for (const PolicyInput* g : graphs) write_graph(w, *g);
  w.put(static_cast<std::uint64_t>(transitions.size()));
  for (std::size_t i = 0; i < transitions.size(); ++i) {
    const Transition& t = *transitions[i];
    w.put(refs[i][0]);
    w.put(static_cast<std::uint64_t>(t.action));
    w.put(t.reward);
    w.put(static_cast<std::uint8_t>(t.done ? 1 : 0));
    w.put(refs[i][1]);
    w.put(static_cast<std::uint64_t>(t.oracle_cost.size()));
    w.put_array(t.oracle_cost.data(), t.oracle_cost.size());
  }
  return bytes;
}

Result<void> ReplayBuffer::save(const fs::path& file) const {
  const std::string bytes = encode_transitions(in_order());
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return make_error(Errc::io, tmp.string() + ": cannot be written");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) return make_error(Errc::io, tmp.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) return make_error(Errc::io, file.string() + ": " + ec.message());
  return ok();
}

Result<std::vector<Transition>> decode_transitions(const std::string& bytes) {
  auto corrupt = [](const std::string& why) { return make_error(Errc::invalid_input, why); };
  Reader r(bytes);
  char head[sizeof magic];
  if (!r.get_array(head, sizeof head)) return corrupt("wrong magic: not written by pegnav train");
  const bool v1 = std::memcmp(head, magic_v1, sizeof magic) == 0;
  if (!v1 && std::memcmp(head, magic, sizeof magic) != 0)
    return corrupt("wrong magic: not written by pegnav train");
  std::uint64_t n_graphs = 0;
  if (!r.get(n_graphs)) return corrupt("truncated header");
  std::vector<std::shared_ptr<const PolicyInput>> graphs;
  for (std::uint64_t i = 0; i < n_graphs; ++i) {
    auto g = std::make_shared<PolicyInput>();
    if (!read_graph(r, *g)) return corrupt("truncated in policy graph " + std::to_string(i));
    if (auto v = validate(*g); !v)
      return corrupt("policy graph " + std::to_string(i) + ": " + v.error().message);
    graphs.push_back(std::move(g));
  }
  std::uint64_t n = 0;
  if (!r.get(n)) return corrupt("truncated before the transitions");
  std::vector<Transition> out;
  for (std::uint64_t i = 0; i < n; ++i) {
    std::uint64_t state = 0, action = 0, next = 0;
    std::uint8_t done = 0;
    Transition t;
    if (!r.get(state) || !r.get(action) || !r.get(t.reward) || !r.get(done) || !r.get(next) ||
        (!v1 && !read_vector(r, t.oracle_cost)))
      return corrupt("truncated in transition " + std::to_string(i));
    const std::string at = "transition " + std::to_string(i) + ": ";
    if (state >= graphs.size()) return corrupt(at + "state refers to no policy graph");
    if (next != no_graph && next >= graphs.size())
      return corrupt(at + "next state refers to no policy graph");
    if (done > 1) return corrupt(at + "done flag is neither 0 nor 1");
    t.state = graphs[state];
    t.next = next == no_graph ? nullptr : graphs[next];
    t.done = done == 1;
    if (action >= t.state->action_count()) return corrupt(at + "action out of range");
    // One value per action (the SAC teacher's costs) or several (the subgoal labels, three).
    if (t.oracle_cost.size() % t.state->action_count() != 0)
      return corrupt(at + "oracle costs do not match the actions");
    if (!t.done && !t.next) return corrupt(at + "no next state although not done");
    t.action = static_cast<std::size_t>(action);
    out.push_back(std::move(t));
  }
  if (r.left() != 0) return corrupt("trailing bytes after the last transition");
  return out;
}

Result<ReplayBuffer> ReplayBuffer::load(const fs::path& file, std::size_t capacity) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(Errc::io, file.string() + ": cannot be read");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto transitions = decode_transitions(bytes);
  if (!transitions)
    return make_error(Errc::invalid_input, file.string() + ": not a usable replay buffer (" +
                                               transitions.error().message +
                                               "); delete it to refill from scratch");
  ReplayBuffer out(capacity);
  for (auto& t : *transitions) out.push(std::move(t));
  return out;
}

}  // namespace pegnav::train
