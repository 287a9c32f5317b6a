#include "strata/mpi/mpi_communicator.hpp"

#define OMPI_SKIP_MPICXX 1  // the C API only: the C++ bindings are deprecated and unused here
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <climits>
#include <stdexcept>
#include <string>

namespace strata {
namespace {

constexpr int kTag = 7;

void check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string(call) + ": " + std::string(text, std::size_t(length)));
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  // Devices render on threads, but only this thread calls MPI.
  check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();  // MPI_Abort does not return; this satisfies [[noreturn]]
}

struct MpiCommunicator::Handle {
  MPI_Comm comm = MPI_COMM_NULL;
};

struct MpiCommunicator::Pending {
  MPI_Request request = MPI_REQUEST_NULL;
  std::vector<std::byte> buffer;  // must outlive the send
};

MpiCommunicator::MpiCommunicator() : handle_(std::make_unique<Handle>()) {
  // Errors come back as codes (checked and thrown), not as the default abort.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  check(MPI_Comm_dup(MPI_COMM_WORLD, &handle_->comm), "MPI_Comm_dup");
  MPI_Comm_set_errhandler(handle_->comm, MPI_ERRORS_RETURN);
  check(MPI_Comm_rank(handle_->comm, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(handle_->comm, &size_), "MPI_Comm_size");
}

MpiCommunicator::~MpiCommunicator() {
  for (auto& p : pending_) MPI_Wait(&p->request, MPI_STATUS_IGNORE);
  MPI_Comm_free(&handle_->comm);
}

void MpiCommunicator::send(int to, std::vector<std::byte> message) {
  if (message.size() > std::size_t(INT_MAX))
    throw std::runtime_error("MpiCommunicator: a " + std::to_string(message.size()) + "-byte message exceeds 2^31 - 1");
  retire_finished_sends();
  auto pending = std::make_unique<Pending>();
  pending->buffer = std::move(message);
  check(MPI_Isend(pending->buffer.data(), int(pending->buffer.size()), MPI_BYTE, to, kTag, handle_->comm,
                  &pending->request),
        "MPI_Isend");
  pending_.push_back(std::move(pending));
}

std::vector<std::byte> MpiCommunicator::receive(int from) {
  std::vector<std::byte> message;
  message.resize(receive_into(from, message).size());
  return message;
}

std::span<const std::byte> MpiCommunicator::receive_into(int from, std::vector<std::byte>& buffer) {
  MPI_Status status;
  check(MPI_Probe(from, kTag, handle_->comm, &status), "MPI_Probe");
  int count = 0;
  check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
  if (buffer.size() < std::size_t(count)) buffer.resize(std::size_t(count));
  check(MPI_Recv(buffer.data(), count, MPI_BYTE, from, kTag, handle_->comm, MPI_STATUS_IGNORE), "MPI_Recv");
  retire_finished_sends();
  return std::span<const std::byte>(buffer.data(), std::size_t(count));
}

std::vector<std::byte> MpiCommunicator::spare_buffer() {
  retire_finished_sends();
  if (spares_.empty()) return {};
  std::vector<std::byte> buffer = std::move(spares_.back());
  spares_.pop_back();
  return buffer;
}

void MpiCommunicator::all_reduce_min(std::span<int> values) {
  if (values.size() > std::size_t(INT_MAX)) throw std::runtime_error("MpiCommunicator: too many values to reduce");
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), int(values.size()), MPI_INT, MPI_MIN, handle_->comm),
        "MPI_Allreduce");
}

std::vector<std::byte> MpiCommunicator::broadcast(std::vector<std::byte> message) {
  unsigned long long bytes = message.size();
  check(MPI_Bcast(&bytes, 1, MPI_UNSIGNED_LONG_LONG, 0, handle_->comm), "MPI_Bcast");
  if (bytes > (unsigned long long)INT_MAX)
    throw std::runtime_error("MpiCommunicator: a " + std::to_string(bytes) + "-byte broadcast exceeds 2^31 - 1");
  message.resize(std::size_t(bytes));
  check(MPI_Bcast(message.data(), int(bytes), MPI_BYTE, 0, handle_->comm), "MPI_Bcast");
  return message;
}

void MpiCommunicator::barrier() { check(MPI_Barrier(handle_->comm), "MPI_Barrier"); }

void MpiCommunicator::retire_finished_sends() {
  // A frame sends at most a few messages per peer; more spares than that would only hold memory.
  const std::size_t kept = 2 * std::size_t(size_) + 2;
  std::erase_if(pending_, [&](const std::unique_ptr<Pending>& p) {
    int done = 0;
    MPI_Test(&p->request, &done, MPI_STATUS_IGNORE);
    if (done != 0 && spares_.size() < kept) spares_.push_back(std::move(p->buffer));
    return done != 0;
  });
}

}  // namespace strata
