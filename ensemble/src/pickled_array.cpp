#include "pickled_array.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "neuroshard/ensemble/data_error.hpp"

extern char** environ;

namespace neuroshard::ensemble {
namespace {

// Prints the array as JSON on stdout, or {"error": "..."} saying what is wrong with the file.
constexpr const char* kDecoder = R"py(
import ast, io, json, pickle, struct, sys


def fail(message):
    print(json.dumps({"error": message}))
    sys.exit(0)


class Dtype:
    def __init__(self, name, align=False, copy=False):
        self.name, self.order = str(name), "|"

    def __setstate__(self, state):
        self.order = state[1]


class Array:
    def __init__(self, *args):
        self.shape, self.dtype, self.fortran, self.data = (0,), None, False, []

    def __setstate__(self, state):
        # numpy's ndarray state: (version, shape, dtype, is_fortran, data); old pickles lack the version.
        _, self.shape, self.dtype, self.fortran, self.data = state if len(state) == 5 else (1,) + tuple(state)


def reconstruct(cls, shape, typecode):
    return Array()


INTEGER_CODES = {"b1": "?", "i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I", "i8": "q", "u8": "Q"}


def integers(dtype, raw):
    name = dtype.name.lstrip("<>|=")
    if name not in INTEGER_CODES:
        raise ValueError(f"an item holds numbers of dtype {dtype.name}, expected integers")
    if isinstance(raw, str):  # a Python 2 pickle's bytes, decoded as latin-1
        raw = raw.encode("latin1")
    code = INTEGER_CODES[name]
    count = len(raw) // struct.calcsize(code)
    return [int(v) for v in struct.unpack(("<" if dtype.order != ">" else ">") + str(count) + code, raw)]


def scalar(dtype, raw):
    return integers(dtype, raw)[0]


ALLOWED = {("numpy.core.multiarray", "_reconstruct"): reconstruct, ("numpy._core.multiarray", "_reconstruct"): reconstruct,
           ("numpy.core.multiarray", "scalar"): scalar, ("numpy._core.multiarray", "scalar"): scalar,
           ("numpy", "ndarray"): Array, ("numpy", "dtype"): Dtype}


class Restricted(pickle.Unpickler):
    def find_class(self, module, name):
        if (module, name) not in ALLOWED:
            raise pickle.UnpicklingError(f"refers to {module}.{name}; only numpy's array classes are allowed")
        return ALLOWED[(module, name)]


def integer(value):
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"holds {type(value).__name__} {value!r} where an integer was expected")
    return value


def plain(item):
    if isinstance(item, bool):
        return int(item)
    if isinstance(item, int):
        return item
    if isinstance(item, (list, tuple)):
        return [integer(v) for v in item]
    if isinstance(item, Array):
        values = item.data if isinstance(item.data, list) else integers(item.dtype, item.data)
        return [integer(v) for v in values]
    raise ValueError(f"holds an item of type {type(item).__name__}, expected an integer or a list of integers")


def main(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:6] != b"\x93NUMPY":
        fail("is not a .npy file (it does not start with numpy's magic string)")
    if data[6] == 1:
        length, start = struct.unpack("<H", data[8:10])[0], 10
    elif data[6] in (2, 3):
        length, start = struct.unpack("<I", data[8:12])[0], 12
    else:
        fail(f"is a .npy file of format version {data[6]}, expected 1, 2 or 3")
    header = ast.literal_eval(data[start:start + length].decode("latin1"))
    if not isinstance(header, dict) or header.get("descr") != "|O":
        fail(f"holds dtype {header.get('descr') if isinstance(header, dict) else '?'}, expected an object array ('|O')")
    shape = tuple(header["shape"])
    array = Restricted(io.BytesIO(data[start + length:]), encoding="latin1").load()
    if not isinstance(array, Array) or not isinstance(array.data, list):
        fail("does not hold a pickled numpy object array after its header")
    count = 1
    for extent in shape:
        count *= extent
    if len(array.data) != count or tuple(array.shape) != shape:
        fail(f"holds {len(array.data)} items of shape {tuple(array.shape)}, its header says shape {shape}")
    # numpy pickles an object array's items in index (C) order whatever its memory order.
    items = [plain(item) for item in array.data]
    print(json.dumps({"shape": list(shape), "items": items}))


try:
    main(sys.argv[1])
except Exception as error:  # every failure is reported to the caller, which names the file
    fail(f"{type(error).__name__}: {error}")
)py";

// Runs `python3 -I -c kDecoder file` and returns what it printed; its stderr is discarded (the
// decoder reports on stdout).
std::string run_decoder(const std::filesystem::path& file) {
  int out[2];
  if (pipe(out) != 0) fail_data("{}: cannot create a pipe to python3: {}", file.string(), std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  posix_spawn_file_actions_addclose(&actions, out[1]);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  const std::string path = file.string();
  std::vector<char*> argv{const_cast<char*>("python3"), const_cast<char*>("-I"), const_cast<char*>("-c"),
                          const_cast<char*>(kDecoder), const_cast<char*>(path.c_str()), nullptr};
  pid_t child = 0;
  const int spawned = posix_spawnp(&child, "python3", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  if (spawned != 0) {
    close(out[0]);
    fail_data("{}: numpy stores an object array pickled, and reading it needs python3, which could not be started "
              "({}); or save the ground truth as a 2-D bool array",
              path, std::strerror(spawned));
  }
  std::string printed;
  char buffer[65536];
  for (;;) {
    const ssize_t n = read(out[0], buffer, sizeof buffer);
    if (n > 0) printed.append(buffer, static_cast<std::size_t>(n));
    if (n == 0 || (n < 0 && errno != EINTR)) break;
  }
  close(out[0]);
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fail_data("{}: python3 failed while decoding the pickled object array (status {})", path, status);
  return printed;
}

}  // namespace

nlohmann::json decode_pickled_object_array(const std::filesystem::path& file) {
  const std::string printed = run_decoder(file);
  nlohmann::json decoded;
  try {
    decoded = nlohmann::json::parse(printed);
  } catch (const nlohmann::json::exception&) {
    fail_data("{}: python3 printed no decoded array (is it Python 3.6 or newer?)", file.string());
  }
  if (decoded.contains("error")) fail_data("{}: {}", file.string(), decoded["error"].get<std::string>());
  if (!decoded.contains("shape") || !decoded.contains("items"))
    fail_data("{}: python3 printed no decoded array", file.string());
  return decoded;
}

}  // namespace neuroshard::ensemble
