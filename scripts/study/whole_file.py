"""Files the study scripts write, whole or not at all (as the C++ tool's fileio::write_file):
a unique temporary beside the file, renamed over it once written; an existing device or FIFO
is written in place, never replaced by a regular file; a directory is refused."""

import errno
import os
import stat
import tempfile


def write_whole(path, text, newline=None):
    """Writes `text` to `path`.  Raises OSError (a directory: IsADirectoryError)."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        st = None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise IsADirectoryError(errno.EISDIR, "it is a directory", path)
    if st is not None and not stat.S_ISREG(st.st_mode):
        with open(path, "w", newline=newline) as f:  # a device or a FIFO: in place
            f.write(text)
        return
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", prefix="." + os.path.basename(path) + ".",
                               suffix=".tmp")
    try:
        with os.fdopen(fd, "w", newline=newline) as f:
            f.write(text)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
