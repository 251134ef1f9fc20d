/*
 * ins_infile.h - open an input file safely (a FIFO once blocked forever).
 *
 * Every reader of strapsim opens its input through ins_infile_open: the file
 * is opened with O_RDONLY | O_NONBLOCK | O_CLOEXEC, so opening a FIFO that no
 * writer holds returns at once instead of blocking; fstat on the open
 * descriptor (no race with a rename between a check and the open) refuses
 * anything that is not a regular file (a FIFO, a directory, a character or
 * block device, a socket) with a message naming the file and what it is;
 * O_NONBLOCK is cleared again for ordinary buffered reads; a size limit is
 * checked before a byte is read.
 */
#ifndef INS_INFILE_H
#define INS_INFILE_H

#include "ins_status.h"

#include <stdio.h>

/*
 * ins_infile_open - open path for reading as a stream.
 * Given: path; noun, what the file should be ("trajectory CSV file"), used in
 * messages; max_bytes, the largest accepted size (0: no limit); out; err.
 * Returned: INS_OK and *out (close with fclose) and, if size_bytes is not
 * NULL, the file's size in *size_bytes. Otherwise *out untouched and
 * INS_ERR_IO ("PATH: cannot open the NOUN (why)", "PATH: the NOUN is a FIFO
 * (expected a regular file)", ...) or INS_ERR_INPUT ("PATH: the NOUN has N
 * bytes (expected at most M bytes)").
 */
ins_status ins_infile_open(const char *path, const char *noun, unsigned long long max_bytes,
                           FILE **out, unsigned long long *size_bytes, ins_err *err);

/*
 * ins_infile_line - one line of a text input as getline(3) returned it (got
 * bytes, its '\n' included), the same for every line reader: strips the LF
 * or CRLF end and, on line 1 (lineno == 1), a UTF-8 byte order mark; *start
 * is then the first character. Returns NULL, or what is wrong with the line:
 * "NUL byte in the line (expected text)", or "carriage return inside the
 * line (expected LF or CRLF line ends, not CR alone)": a file of CR-only
 * line ends (classic Mac OS) is one long line, refused here in these words
 * by every reader instead of as whatever its first "line" looks like.
 */
const char *ins_infile_line(char *line, size_t got, unsigned long lineno, char **start);

/*
 * ins_infile_kind - "a FIFO", "a directory", "a character device", "a block
 * device", "a socket", "a regular file" or "not a regular file" for a
 * st_mode value.
 */
const char *ins_infile_kind(unsigned int st_mode);

#endif
