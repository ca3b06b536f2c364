#include "granflow/io/collective_write.hpp"

#include <climits>
#include <exception>
#include <stdexcept>
#include <string>

namespace granflow {

void collectively(MPI_Comm comm, const std::function<void()>& local_work) {
  std::string message;
  try {
    local_work();
  } catch (const std::exception& error) {
    message = error.what();
    if (message.empty()) message = "a write failed";
  }
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const int mine = message.empty() ? INT_MAX : rank;
  int first = INT_MAX;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == INT_MAX) return;
  int length = static_cast<int>(message.size());
  MPI_Bcast(&length, 1, MPI_INT, first, comm);
  message.resize(static_cast<std::size_t>(length));
  MPI_Bcast(message.data(), length, MPI_CHAR, first, comm);
  throw std::runtime_error(message);
}

}  // namespace granflow
