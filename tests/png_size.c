/*
 * png_size.c - print the width and height of a PNG file as "W H".
 *
 *   png_size FILE.png
 *
 * Reads the 8-byte PNG signature and the IHDR chunk, which the PNG
 * specification (ISO/IEC 15948, §5.2 and §11.2.2) puts first: length 13,
 * type "IHDR", then width and height as 4-byte big-endian integers.
 * Exit status 0 on success, 1 when the file is not a PNG or cannot be read.
 */
#include <stdio.h>
#include <string.h>

/* 4 bytes big-endian. */
static unsigned long be32(const unsigned char *p)
{
    return ((unsigned long)p[0] << 24) | ((unsigned long)p[1] << 16) | ((unsigned long)p[2] << 8) |
           (unsigned long)p[3];
}

int main(int argc, char **argv)
{
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char head[24];
    if (argc != 2) {
        fprintf(stderr, "usage: png_size FILE.png\n");
        return 1;
    }
    FILE *f = fopen(argv[1], "rb");
    if (f == NULL) {
        perror(argv[1]);
        return 1;
    }
    const size_t got = fread(head, 1, sizeof head, f);
    fclose(f);
    if (got != sizeof head || memcmp(head, signature, 8) != 0 || be32(head + 8) != 13 ||
        memcmp(head + 12, "IHDR", 4) != 0) {
        fprintf(stderr, "%s: not a PNG file (no signature and IHDR chunk)\n", argv[1]);
        return 1;
    }
    printf("%lu %lu\n", be32(head + 16), be32(head + 20));
    return 0;
}
