#include "pegnav/mpi/comm.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>

namespace pegnav::mpi {

bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

Result<Session> Session::start() {
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
    return make_error(Errc::internal, "--mpi: MPI_Init_thread failed");
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  Session s(rank, ranks);
  if (provided < MPI_THREAD_SERIALIZED)
    return make_error(Errc::internal,
                      "--mpi: this MPI library does not support MPI_THREAD_SERIALIZED");
  return s;
}

Session::~Session() {
  if (live_) MPI_Finalize();
}

void broadcast(std::string& bytes) {
  unsigned long long n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  bytes.resize(n);
  if (n > 0) MPI_Bcast(bytes.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
}

namespace {

/// Waiting on MPI without spinning: Open MPI's blocking calls poll a core at 100 %, which on a
/// small machine takes it from the ranks' own work.
void pause() {
  std::this_thread::sleep_for(std::chrono::microseconds(200));
}

Message take(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
  MPI_Recv(m.bytes.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return m;
}

int source_of(int from) {
  return from < 0 ? MPI_ANY_SOURCE : from;
}
int tag_of(int tag) {
  return tag < 0 ? MPI_ANY_TAG : tag;
}

}  // namespace

void send(int to, int tag, const std::string& bytes) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    std::fprintf(stderr, "pegnav: an MPI message of %zu bytes is over MPI's 2 GiB count\n",
                 bytes.size());
    abort_job(2);
  }
  MPI_Request request;
  MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD,
            &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    pause();
  }
}

Message receive(int from, int tag) {
  for (;;) {
    if (auto m = try_receive(from, tag)) return std::move(*m);
    pause();
  }
}

std::optional<Message> try_receive(int from, int tag) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source_of(from), tag_of(tag), MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  return take(status);
}

void abort_job(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();  // MPI_Abort does not return
}

}  // namespace pegnav::mpi
