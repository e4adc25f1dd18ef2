// Cluster over MPI. Rank 0 holds one queue of tasks for the whole job: its own threads take
// tasks from it one at a time, and a communication thread hands chunks of it to the other
// ranks as they run low (guided self-scheduling: a chunk is a share of what is left, so the
// chunks shrink towards the end and uneven task costs even out). Outcomes come back to the
// communication thread, which alone delivers them to the batches' sinks (so the store has
// one writer) and flushes each sink once per group of outcomes received together. Only that
// thread calls MPI on rank 0 (MPI_THREAD_SERIALIZED); on the other ranks the main thread
// does, while their compute threads work.
// Built as the loadable module halfcar_mpi.so, which only distributed/cluster.cc opens, when
// an MPI launcher started the process.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <list>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <vector>

#include "distributed/cluster_backend.h"

namespace halfcar {
namespace {

constexpr int kTagTasks = 1;    // rank 0 -> worker: a chunk of tasks
constexpr int kTagResults = 2;  // worker -> rank 0: outcomes
constexpr int kTagStop = 3;     // rank 0 -> worker: no more tasks

// How long an idle communication loop sleeps between polls. Blocking MPI calls would spin a
// core (Open MPI polls), which ranks sharing a node cannot afford.
constexpr auto kPoll = std::chrono::microseconds(50);
constexpr auto kIdlePollMax = std::chrono::microseconds(400);
// How often a loop whose rank is computing looks for messages. It is woken by every outcome
// its own threads produce, and a worker holds kBuffer tasks per thread beyond the ones
// running, so a longer sleep costs no idle time; 50 us here cost a 2-rank sweep of 0.25-ms
// designs about a fifth of its speed in wake-ups.
constexpr auto kBusyPoll = std::chrono::microseconds(1000);
constexpr size_t kBuffer = 4;
// At most this many tasks per message.
constexpr size_t kMaxChunk = 64;

// ---- messages: little binary records (the ranks run the same build) ------------------------

class Writer {
 public:
  void U8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void U64(std::uint64_t v) { Raw(&v, sizeof v); }
  void F64(double v) { Raw(&v, sizeof v); }
  void Text(const std::string& s) {
    U64(s.size());
    bytes_.append(s);
  }
  std::string& bytes() { return bytes_; }

 private:
  void Raw(const void* p, size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  std::uint8_t U8() {
    Need(1);
    return static_cast<std::uint8_t>(bytes_[at_++]);
  }
  std::uint64_t U64() {
    std::uint64_t v;
    Raw(&v, sizeof v);
    return v;
  }
  double F64() {
    double v;
    Raw(&v, sizeof v);
    return v;
  }
  std::string Text() {
    const std::uint64_t n = U64();
    Need(n);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }

 private:
  void Need(std::uint64_t n) const {
    if (n > bytes_.size() - at_) throw std::runtime_error("truncated message between ranks");
  }
  void Raw(void* p, size_t n) {
    Need(n);
    std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  const std::string& bytes_;
  size_t at_ = 0;
};

struct QueuedTask {
  std::uint64_t id = 0;
  const Task* task = nullptr;
};

std::string EncodeTasks(const std::vector<QueuedTask>& tasks) {
  Writer w;
  w.U64(tasks.size());
  for (const QueuedTask& q : tasks) {
    w.U64(q.id);
    w.U64(static_cast<std::uint64_t>(q.task->kind));
    w.U64(static_cast<std::uint64_t>(std::max(q.task->max_threads, 1)));
    w.Text(q.task->input);
  }
  return std::move(w.bytes());
}

using Outcomes = std::vector<std::pair<std::uint64_t, TaskOutcome>>;

std::string EncodeOutcomes(const Outcomes& outcomes) {
  Writer w;
  w.U64(outcomes.size());
  for (const auto& [id, o] : outcomes) {
    w.U64(id);
    w.U8(static_cast<std::uint8_t>(o.failure));
    w.F64(o.wall_time);
    w.Text(o.reason);
    w.Text(o.output);
  }
  return std::move(w.bytes());
}

Outcomes DecodeOutcomes(const std::string& bytes) {
  Reader r(bytes);
  Outcomes out(r.U64());
  for (auto& [id, o] : out) {
    id = r.U64();
    o.failure = static_cast<TaskFailure>(r.U8());
    o.wall_time = r.F64();
    o.reason = r.Text();
    o.output = r.Text();
  }
  return out;
}

// ---- point-to-point --------------------------------------------------------------------------

// Nonblocking sends whose buffers live until they complete.
class Sender {
 public:
  void Send(std::string bytes, int destination, int tag) {
    Pending& p = pending_.emplace_back();
    p.bytes = std::move(bytes);
    MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, destination, tag,
              MPI_COMM_WORLD, &p.request);
  }
  // Drops the sends that completed; whether any are still in flight.
  bool Progress() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
    return !pending_.empty();
  }
  void Finish() {
    while (Progress()) std::this_thread::sleep_for(kPoll);
  }

 private:
  struct Pending {
    std::string bytes;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::list<Pending> pending_;
};

// The next message from `source` with `tag` (MPI_ANY_... allowed), if one has arrived.
bool Receive(int source, int tag, std::string& bytes, MPI_Status& status) {
  int arrived = 0;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &arrived, &status);
  if (!arrived) return false;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  bytes.resize(static_cast<size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return true;
}

// ---- this rank's threads -----------------------------------------------------------------------

// Queued tasks and the threads computing them. A task takes Need(task) of the rank's threads
// (1, or as many of the threads as it can use), and starts when that many are free: tasks
// that can use several run side by side as far as the threads allow (16 threads, points of 3
// batches: 5 at once), one alone with every thread if it can use them all. Tasks start here
// in queue order (none passes one waiting for threads); those given to other ranks are taken
// by kind, passing tasks of the other kind. Each outcome goes to `done` from the thread that
// computed it.
class ComputePool {
 public:
  using Done = std::function<void(std::uint64_t, TaskOutcome)>;

  ComputePool(TaskFunction function, int threads, Done done)
      : function_(std::move(function)), threads_(threads), done_(std::move(done)) {
    for (int t = 0; t < threads_; ++t) pool_.emplace_back([this] { Loop(); });
  }
  ~ComputePool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    ready_.notify_all();
    for (auto& t : pool_) t.join();
  }

  // The threads `task` is given on a rank (each rank has this rank's thread count).
  int Need(const Task& task) const { return std::clamp(task.max_threads, 1, threads_); }

  void Push(const std::vector<QueuedTask>& tasks) {
    {
      std::lock_guard lock(mutex_);
      queue_.insert(queue_.end(), tasks.begin(), tasks.end());
    }
    ready_.notify_all();
  }

  // Queued tasks of the kind at the front (one-thread, or able to use more), for another rank
  // with `free_threads` of its threads not taken by what it holds: up to `count` one-thread
  // tasks, or as many of the others as fit in its free threads. The tasks this rank's free
  // threads are about to take stay.
  std::vector<QueuedTask> TakeForRemote(size_t count, int free_threads) {
    std::vector<QueuedTask> out;
    {
      std::lock_guard lock(mutex_);
      if (queue_.empty()) return out;
      const bool multi = Need(*queue_.front().task) > 1;
      int here = threads_ - busy_;  // what this rank's free threads take first
      int there = free_threads;
      for (auto it = queue_.begin(); it != queue_.end();) {
        const int need = Need(*it->task);
        if ((need > 1) != multi) {
          ++it;
          continue;
        }
        if (here >= need) {
          here -= need;
          ++it;
          continue;
        }
        if (multi ? there < need : out.size() >= count) break;
        there -= need;
        out.push_back(*it);
        it = queue_.erase(it);
      }
    }
    // A new front task may fit where the one taken did not.
    if (!out.empty()) ready_.notify_all();
    return out;
  }

  size_t queued() const {
    std::lock_guard lock(mutex_);
    return queue_.size();
  }
  // The threads the front task needs (0: nothing queued).
  int front_need() const {
    std::lock_guard lock(mutex_);
    return queue_.empty() ? 0 : Need(*queue_.front().task);
  }

 private:
  void Loop() {
    for (;;) {
      QueuedTask item;
      int need = 1;
      {
        std::unique_lock lock(mutex_);
        std::deque<QueuedTask>::iterator it;
        // The front task, once its threads are free (it holds back those behind it).
        ready_.wait(lock, [&] {
          return stop_ || (!queue_.empty() && busy_ + Need(*queue_.front().task) <= threads_);
        });
        if (stop_) return;
        item = queue_.front();
        queue_.pop_front();
        need = Need(*item.task);
        busy_ += need;
      }
      TaskOutcome outcome = RunTaskSafely(function_, *item.task, need);
      {
        std::lock_guard lock(mutex_);
        busy_ -= need;
      }
      ready_.notify_all();  // its threads may let a waiting task start
      done_(item.id, std::move(outcome));
    }
  }

  TaskFunction function_;
  int threads_;
  Done done_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<QueuedTask> queue_;
  int busy_ = 0;  // threads taken by the running tasks
  bool stop_ = false;
  std::vector<std::thread> pool_;
};

// ---- rank 0 ----------------------------------------------------------------------------------

class ClusterExecutor final : public TaskExecutor {
 public:
  ClusterExecutor(TaskFunction function, int threads, int size)
      : threads_(threads), size_(size), outstanding_(static_cast<size_t>(size), 0),
        held_threads_(static_cast<size_t>(size), 0),
        pool_(std::move(function), threads,
              [this](std::uint64_t id, TaskOutcome o) { OnLocalOutcome(id, std::move(o)); }) {
    comm_ = std::thread([this] { CommunicationLoop(); });
  }

  ~ClusterExecutor() override {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    comm_.join();
  }

  void Run(const std::vector<Task>& tasks, TaskSink& sink) override {
    if (tasks.empty()) return;
    Batch batch{&sink, tasks.size(), nullptr};
    std::vector<QueuedTask> queued;
    queued.reserve(tasks.size());
    {
      std::lock_guard lock(mutex_);
      for (size_t i = 0; i < tasks.size(); ++i) {
        const std::uint64_t id = next_id_++;
        entries_.emplace(id, Entry{&batch, i});
        queued.push_back({id, &tasks[i]});
      }
    }
    pool_.Push(queued);
    {
      std::lock_guard lock(mutex_);
      new_work_ = true;
    }
    wake_.notify_all();
    std::unique_lock lock(mutex_);
    finished_.wait(lock, [&] { return batch.remaining == 0; });
    if (batch.error) std::rethrow_exception(batch.error);
  }

  int ranks() const override { return size_; }
  int threads_per_rank() const override { return threads_; }

 private:
  struct Batch {
    TaskSink* sink;
    size_t remaining;
    std::exception_ptr error;
  };
  struct Entry {
    Batch* batch;
    size_t index;
  };

  void OnLocalOutcome(std::uint64_t id, TaskOutcome outcome) {
    {
      std::lock_guard lock(mutex_);
      local_outcomes_.emplace_back(id, std::move(outcome));
    }
    wake_.notify_all();
  }

  // Hands outcomes to their batches' sinks, flushes each sink once, then releases the batches
  // that are complete (their Run returns only after their outcomes are flushed).
  void Deliver(Outcomes& outcomes) {
    std::vector<std::pair<Batch*, size_t>> touched;
    for (auto& [id, outcome] : outcomes) {
      Entry entry;
      {
        std::lock_guard lock(mutex_);
        const auto it = entries_.find(id);
        if (it == entries_.end()) continue;
        entry = it->second;
        entries_.erase(it);
      }
      Batch* batch = entry.batch;
      auto t = std::find_if(touched.begin(), touched.end(),
                            [&](const auto& p) { return p.first == batch; });
      if (t == touched.end()) t = touched.insert(touched.end(), {batch, 0});
      ++t->second;
      if (batch->error) continue;
      try {
        batch->sink->Deliver(entry.index, std::move(outcome));
      } catch (...) {
        batch->error = std::current_exception();
      }
    }
    for (auto& [batch, count] : touched) {
      if (!batch->error) {
        try {
          batch->sink->Flush();
        } catch (...) {
          batch->error = std::current_exception();
        }
      }
      std::lock_guard lock(mutex_);
      batch->remaining -= count;
    }
    if (!touched.empty()) finished_.notify_all();
  }

  void CommunicationLoop() {
    Sender sender;
    std::string bytes;
    for (;;) {
      bool active = false;
      Outcomes outcomes;
      {
        std::lock_guard lock(mutex_);
        outcomes.swap(local_outcomes_);
        new_work_ = false;
      }
      MPI_Status status;
      while (Receive(MPI_ANY_SOURCE, kTagResults, bytes, status)) {
        Outcomes remote = DecodeOutcomes(bytes);
        const auto source = static_cast<size_t>(status.MPI_SOURCE);
        outstanding_[source] -= remote.size();
        for (const auto& [id, outcome] : remote) {
          if (const auto it = sent_need_.find(id); it != sent_need_.end()) {
            held_threads_[source] -= it->second;
            sent_need_.erase(it);
          }
        }
        std::move(remote.begin(), remote.end(), std::back_inserter(outcomes));
      }
      if (!outcomes.empty()) {
        Deliver(outcomes);
        active = true;
      }
      active = Dispatch(sender) || active;
      const bool sending = sender.Progress();
      bool remote_work = sending;
      for (size_t w = 1; w < outstanding_.size(); ++w) remote_work = remote_work || outstanding_[w] > 0;
      std::unique_lock lock(mutex_);
      if (stop_ && entries_.empty() && !remote_work) break;
      if (active) continue;
      const auto woken = [&] { return stop_ || new_work_ || !local_outcomes_.empty(); };
      if (remote_work) {
        wake_.wait_for(lock, kBusyPoll, woken);
      } else {
        wake_.wait(lock, woken);
      }
    }
    for (int w = 1; w < size_; ++w) sender.Send(std::string(), w, kTagStop);
    sender.Finish();
  }

  // Sends chunks to the ranks that run low: one-thread tasks when a rank holds no more than
  // kBuffer times its thread count (its buffer against the round trip and the busy poll);
  // tasks that can use more threads as far as the threads the rank's held tasks leave free
  // allow (no buffer: such a task runs long enough that a round trip is nothing beside it).
  bool Dispatch(Sender& sender) {
    bool sent = false;
    for (int w = 1; w < size_; ++w) {
      size_t& held = outstanding_[static_cast<size_t>(w)];
      int& held_threads = held_threads_[static_cast<size_t>(w)];
      const size_t queued = pool_.queued();
      if (queued == 0) break;
      const bool multi = pool_.front_need() > 1;
      if (multi ? held_threads >= threads_ : held > kBuffer * static_cast<size_t>(threads_)) continue;
      const size_t slots = static_cast<size_t>(size_) * static_cast<size_t>(threads_);
      const size_t chunk =
          std::clamp(queued / (2 * slots), static_cast<size_t>(threads_), kMaxChunk);
      const std::vector<QueuedTask> tasks =
          pool_.TakeForRemote(chunk, std::max(threads_ - held_threads, 0));
      if (tasks.empty()) continue;
      sender.Send(EncodeTasks(tasks), w, kTagTasks);
      held += tasks.size();
      for (const QueuedTask& q : tasks) {
        const int need = pool_.Need(*q.task);
        held_threads += need;
        sent_need_.emplace(q.id, need);
      }
      sent = true;
    }
    return sent;
  }

  int threads_;
  int size_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  std::unordered_map<std::uint64_t, Entry> entries_;  // tasks of running batches, by id
  Outcomes local_outcomes_;
  std::vector<size_t> outstanding_;  // tasks each rank holds (communication thread only)
  std::vector<int> held_threads_;    // and the threads they take there (the same)
  std::unordered_map<std::uint64_t, int> sent_need_;  // tasks sent: their threads (the same)
  std::uint64_t next_id_ = 1;
  bool new_work_ = false;
  bool stop_ = false;
  ComputePool pool_;
  std::thread comm_;
};

// ---- the job ---------------------------------------------------------------------------------

class MpiCluster final : public ClusterBackend {
 public:
  MpiCluster(int* argc, char*** argv) {
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      // A library loaded before MPI that defines MPI_Init (sequential MUMPS does) took the call.
      std::fprintf(stderr, "halfcar: MPI_Init did not reach the MPI library; the process "
                           "loads another library that defines MPI symbols before it\n");
      std::exit(1);
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    if (provided < MPI_THREAD_SERIALIZED) {
      if (rank_ == 0) {
        std::fprintf(stderr, "halfcar: the MPI library does not provide MPI_THREAD_SERIALIZED\n");
      }
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &ranks_on_node_);
    MPI_Comm_free(&node);
  }

  ~MpiCluster() override {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int ranks_on_node() const override { return ranks_on_node_; }

  ClusterAgreement Agree(bool ok) const override {
    int local[2] = {ok ? 1 : 0, rank_ != 0 || ok ? 1 : 0};
    int all[2] = {0, 0};
    MPI_Allreduce(local, all, 2, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return {all[0] == 1, all[1] == 1};
  }

  std::unique_ptr<TaskExecutor> MakeExecutor(TaskFunction function, int threads) const override {
    return std::make_unique<ClusterExecutor>(std::move(function), std::max(1, threads), size_);
  }

  void Serve(TaskFunction function, int threads) const override;

  [[noreturn]] void Abort(int code) const override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);
  }

 private:
  int rank_ = 0;
  int size_ = 1;
  int ranks_on_node_ = 1;
};

void MpiCluster::Serve(TaskFunction function, int threads) const {
  std::mutex mutex;
  std::condition_variable wake;
  Outcomes finished;
  // Tasks received and not yet answered (node-based: the pool's pointers stay valid).
  std::unordered_map<std::uint64_t, Task> held;
  ComputePool pool(std::move(function), std::max(1, threads),
                   [&](std::uint64_t id, TaskOutcome outcome) {
                     {
                       std::lock_guard lock(mutex);
                       finished.emplace_back(id, std::move(outcome));
                     }
                     wake.notify_all();
                   });
  Sender sender;
  std::string bytes;
  bool stopping = false;
  auto idle_poll = kPoll;
  while (!(stopping && held.empty())) {
    bool active = false;
    MPI_Status status;
    while (!stopping && Receive(0, MPI_ANY_TAG, bytes, status)) {
      if (status.MPI_TAG == kTagStop) {
        stopping = true;
        break;
      }
      Reader r(bytes);
      std::vector<QueuedTask> queued(r.U64());
      for (QueuedTask& q : queued) {
        q.id = r.U64();
        Task task;
        task.kind = static_cast<int>(r.U64());
        task.max_threads = static_cast<int>(r.U64());
        task.input = r.Text();
        q.task = &held.emplace(q.id, std::move(task)).first->second;
      }
      pool.Push(queued);
      active = true;
    }
    Outcomes done;
    {
      std::lock_guard lock(mutex);
      done.swap(finished);
    }
    if (!done.empty()) {
      for (const auto& entry : done) held.erase(entry.first);
      sender.Send(EncodeOutcomes(done), 0, kTagResults);
      active = true;
    }
    sender.Progress();
    if (active) {
      idle_poll = kPoll;
      continue;
    }
    // Computing: woken by each outcome, polling for messages; idle: backing off.
    std::unique_lock lock(mutex);
    wake.wait_for(lock, held.empty() ? idle_poll : kBusyPoll, [&] { return !finished.empty(); });
    if (held.empty()) idle_poll = std::min(idle_poll * 2, kIdlePollMax);
  }
  sender.Finish();
}

}  // namespace
}  // namespace halfcar

extern "C" __attribute__((visibility("default"))) const char* halfcar_mpi_abi(void) {
  static const std::string abi = halfcar::MpiPluginAbi();
  return abi.c_str();
}

extern "C" __attribute__((visibility("default"))) halfcar::ClusterBackend* halfcar_mpi_join(
    int* argc, char*** argv) {
  return new halfcar::MpiCluster(argc, argv);
}
