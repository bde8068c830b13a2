/* Deflate compressor (RFC 1951) with an optional zlib wrapper (RFC 1950), streaming
 * through a write callback with bounded scratch.
 * SPDX-License-Identifier: MIT
 *
 * References: RFC 1951 (deflate: LZ77 with a 32 KiB window, length/distance codes,
 * stored, fixed and dynamic Huffman blocks, the code-length alphabet); RFC 1950 (zlib
 * header, Adler-32 trailer); the hash-chain match finder and lazy evaluation follow the
 * description of zlib's deflate (Gailly and Adler, "algorithm.txt"); the length limit
 * uses the bit-count adjustment of ITU T.81 (JPEG) annex K.3, which keeps the Kraft sum
 * at exactly 1, so every code is complete.
 *
 * Layout of the scratch (see ust_deflate_scratch_size): the window (2 x 32 KiB, the
 * history and the lookahead), hash heads (2^15 x 2 bytes), chain links (32 KiB x 2
 * bytes), one block's symbols (16384 x 3 bytes), the output buffer (16 KiB) and the
 * state with its Huffman tables.
 *
 * Complexity: per input byte one hash insert and, at a position where a match is looked
 * for, at most `chain` candidates (level table below), each compared up to 258 bytes;
 * each block costs O(symbols + 286 log) for its codes. Time is O(n) for a fixed level.
 */
#include "ust_internal.h"
#include "ust_image.h"

/* The zlib wrapper's checksum (RFC 1950 section 8.2), owned here with the wrapper;
 * image.c also uses it where it frames a zlib stream itself. */
uint32_t ust_adler32(uint32_t adler, const void *p, size_t n)
{
    /* 5552 is the largest block after which s2 cannot overflow 32 bits (RFC 1950 / zlib
     * NMAX): 255 n (n + 1) / 2 + (n + 1) (65520) < 2^32. */
    const uint8_t *b = (const uint8_t *)p;
    uint32_t s1 = adler & 0xFFFFu, s2 = (adler >> 16) & 0xFFFFu;
    while (n > 0) {
        size_t k = n < 5552u ? n : 5552u, i;
        n -= k;
        for (i = 0; i < k; i++) {
            s1 += b[i];
            s2 += s1;
        }
        b += k;
        s1 %= 65521u;
        s2 %= 65521u;
    }
    return (s2 << 16) | s1;
}

#define DF_WSIZE 32768u
#define DF_WMASK (DF_WSIZE - 1u)
#define DF_HBITS 15u
#define DF_HSIZE (1u << DF_HBITS)
#define DF_HMASK (DF_HSIZE - 1u)
#define DF_MIN_MATCH 3u
#define DF_MAX_MATCH 258u
#define DF_MIN_LOOKAHEAD (DF_MAX_MATCH + DF_MIN_MATCH + 1u)
/* Longest distance used: after a slide the window keeps DF_WSIZE - DF_MIN_LOOKAHEAD
 * bytes behind the current position (as zlib's MAX_DIST). */
#define DF_MAX_DIST (DF_WSIZE - DF_MIN_LOOKAHEAD)
#define DF_TOO_FAR 4096u /* a 3-byte match farther than this is not worth its bits */
#define DF_SYMS 16384u  /* symbols per block */
#define DF_OUT 16384u   /* output buffer */
#define DF_L_CODES 286u /* literal/length alphabet: 0..255, 256 end of block, 257..285 */
#define DF_D_CODES 30u
#define DF_BL_CODES 19u
#define DF_MAX_BITS 15u
#define DF_MAX_BL_BITS 7u
#define DF_NODES (2u * DF_L_CODES)

/* Length codes 257..285: base length and extra bits; distance codes 0..29 likewise. */
static const uint16_t len_base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,
                                      15, 17, 19, 23, 27, 31, 35, 43, 51,  59,
                                      67, 83, 99, 115, 131, 163, 195, 227, 258};
static const uint8_t len_extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
static const uint16_t dist_base[30] = {1,    2,    3,    4,    5,    7,     9,     13,
                                       17,   25,   33,   49,   65,   97,    129,   193,
                                       257,  385,  513,  769,  1025, 1537,  2049,  3073,
                                       4097, 6145, 8193, 12289, 16385, 24577};
static const uint8_t dist_extra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                       6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
/* Order in which the code-length code lengths are sent (RFC 1951 3.2.7). */
static const uint8_t bl_order[DF_BL_CODES] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                              11, 4,  12, 3, 13, 2, 14, 1, 15};

/* Match finder settings per level 1..9 (zlib's table for the lazy levels). */
typedef struct df_config {
    uint16_t good; /* prev match at least this long: search a quarter of the chain */
    uint16_t lazy; /* prev match at least this long: do not look for a better one */
    uint16_t nice; /* stop searching at a match this long */
    uint16_t chain;
} df_config;

static const df_config df_levels[10] = {
    {0, 0, 0, 0},          {4, 4, 8, 4},         {4, 5, 16, 8},       {4, 6, 32, 32},
    {4, 4, 16, 16},        {8, 16, 32, 32},      {8, 16, 128, 128},   {8, 32, 128, 256},
    {32, 128, 258, 1024},  {32, 258, 258, 4096}};

/* One Huffman code: lengths and bit-reversed codes (deflate sends codes MSB first
 * inside an LSB-first bit stream). */
typedef struct df_tree {
    uint8_t len[DF_L_CODES];
    uint16_t code[DF_L_CODES];
} df_tree;

struct usti_deflate {
    ust_write_fn write;
    void *ctx;
    ust_status st;
    int level;
    df_config cfg;
    bool zlib;
    bool done;
    uint32_t adler;
    ust_arena *scratch;
    ust_arena_mark mark;

    uint8_t *win;   /* 2 DF_WSIZE */
    uint16_t *head; /* DF_HSIZE: latest position of each hash, 0 = none */
    uint16_t *prev; /* DF_WSIZE: previous position of the same hash */
    uint8_t *sym_lc;    /* literal, or match length - 3 */
    uint16_t *sym_dist; /* 0 for a literal, else the distance */
    uint32_t sym_n;
    long block_start; /* window index of the block's first byte (< 0: slid out) */
    uint32_t strstart, lookahead;
    uint32_t match_length, match_start, prev_length, prev_match;
    bool match_available;

    uint32_t freq_l[DF_L_CODES];
    uint32_t freq_d[DF_D_CODES];
    uint8_t lcode[256]; /* length - 3 -> code - 257 */
    uint8_t dcode[512]; /* distance - 1 -> code, as zlib's dist_code */

    /* Huffman construction work areas. */
    uint16_t hsym[DF_L_CODES];
    uint32_t hw[DF_NODES];
    uint16_t hpar[DF_NODES];
    uint16_t hdepth[DF_NODES];
    uint16_t bl_count[DF_NODES];

    df_tree lt, dt, bt;

    uint32_t bitbuf;
    unsigned bitcnt;
    uint8_t *out;
    size_t out_n;
};

/* ---- Output -------------------------------------------------------------------------- */

static void df_out_flush(struct usti_deflate *s)
{
    if (s->out_n > 0 && s->st == UST_OK) {
        s->st = s->write(s->ctx, s->out, s->out_n);
    }
    s->out_n = 0;
}

static void df_out_byte(struct usti_deflate *s, unsigned b)
{
    s->out[s->out_n++] = (uint8_t)b;
    if (s->out_n == DF_OUT) {
        df_out_flush(s);
    }
}

/* Appends the low n (<= 16) bits of v, LSB first. */
static void put_bits(struct usti_deflate *s, uint32_t v, unsigned n)
{
    s->bitbuf |= v << s->bitcnt;
    s->bitcnt += n;
    while (s->bitcnt >= 8u) {
        df_out_byte(s, s->bitbuf & 0xFFu);
        s->bitbuf >>= 8;
        s->bitcnt -= 8u;
    }
}

static void put_align(struct usti_deflate *s)
{
    if (s->bitcnt > 0) {
        put_bits(s, 0, 8u - s->bitcnt);
    }
}

/* ---- Huffman codes ---------------------------------------------------------------------- */

static unsigned bit_reverse(unsigned code, unsigned len)
{
    unsigned r = 0;
    while (len-- > 0) {
        r = (r << 1) | (code & 1u);
        code >>= 1;
    }
    return r;
}

/* Canonical codes of the lengths t->len[0..n-1] (RFC 1951 3.2.2). */
static void tree_codes(df_tree *t, unsigned n)
{
    unsigned count[DF_MAX_BITS + 1], next[DF_MAX_BITS + 1], i, code = 0;
    memset(count, 0, sizeof count);
    for (i = 0; i < n; i++) {
        count[t->len[i]]++;
    }
    count[0] = 0;
    for (i = 1; i <= DF_MAX_BITS; i++) {
        code = (code + count[i - 1]) << 1;
        next[i] = code;
    }
    for (i = 0; i < n; i++) {
        unsigned l = t->len[i];
        t->code[i] = (uint16_t)(l != 0 ? bit_reverse(next[l]++, l) : 0);
    }
}

/* Length-limited Huffman code of freq[0..n-1] into t->len (0 for unused symbols): an
 * optimal code by the two-queue method on the symbols sorted by (frequency, symbol),
 * then, if deeper than `limit`, the T.81 K.3 adjustment of the counts per length, and
 * the lengths given back shortest first to the most frequent symbols. At least two
 * symbols get a code (symbols 0 and 1 added with weight 1 when fewer are used), so
 * every code is complete. Deterministic. */
static void tree_build(struct usti_deflate *s, const uint32_t *freq, unsigned n,
                       unsigned limit, df_tree *t)
{
    uint16_t *sym = s->hsym, *par = s->hpar, *depth = s->hdepth, *blc = s->bl_count;
    uint32_t *w = s->hw;
    unsigned k = 0, i, j, li, qi, maxd = 0;
    memset(t->len, 0, n);
    for (i = 0; i < n; i++) {
        if (freq[i] != 0) {
            sym[k++] = (uint16_t)i;
        }
    }
    for (i = 0; k < 2u && i < 2u; i++) {
        /* Pad to two codes with symbol 0 or 1 (weight 0 in the sort, 1 below). */
        for (j = 0; j < k && sym[j] != i; j++) {
        }
        if (j == k) {
            sym[k++] = (uint16_t)i;
        }
    }
    /* Insertion sort by (frequency, symbol): at most 286 entries. */
    for (i = 1; i < k; i++) {
        uint16_t v = sym[i];
        uint32_t fv = freq[v];
        j = i;
        while (j > 0 && (freq[sym[j - 1]] > fv || (freq[sym[j - 1]] == fv && sym[j - 1] > v))) {
            sym[j] = sym[j - 1];
            j--;
        }
        sym[j] = v;
    }
    for (i = 0; i < k; i++) {
        w[i] = freq[sym[i]] != 0 ? freq[sym[i]] : 1u;
    }
    /* Two queues: leaves 0..k-1 in order, internal nodes k..2k-2 created in order. */
    li = 0;
    qi = k;
    for (j = k; j < 2u * k - 1u; j++) {
        unsigned pick[2], q;
        for (q = 0; q < 2u; q++) {
            if (li < k && (qi >= j || w[li] <= w[qi])) {
                pick[q] = li++;
            } else {
                pick[q] = qi++;
            }
        }
        w[j] = w[pick[0]] + w[pick[1]];
        par[pick[0]] = (uint16_t)j;
        par[pick[1]] = (uint16_t)j;
    }
    depth[2u * k - 2u] = 0;
    for (i = 2u * k - 2u; i-- > 0;) {
        depth[i] = (uint16_t)(depth[par[i]] + 1u);
    }
    memset(blc, 0, (k + 1u) * sizeof *blc);
    for (i = 0; i < k; i++) {
        blc[depth[i]]++;
        if (depth[i] > maxd) {
            maxd = depth[i];
        }
    }
    for (i = maxd; i > limit; i--) {
        while (blc[i] > 0) {
            j = i - 2u;
            while (blc[j] == 0) {
                j--;
            }
            blc[i] = (uint16_t)(blc[i] - 2u);
            blc[i - 1u]++;
            blc[j + 1u] = (uint16_t)(blc[j + 1u] + 2u);
            blc[j]--;
        }
    }
    /* Shortest lengths to the most frequent symbols (the end of the sorted list). */
    j = k;
    for (i = 1; i <= limit && i <= maxd; i++) {
        unsigned c = blc[i];
        while (c-- > 0) {
            t->len[sym[--j]] = (uint8_t)i;
        }
    }
    UST_ASSERT(j == 0);
    tree_codes(t, n);
}

/* ---- Blocks -------------------------------------------------------------------------- */

static unsigned dcode_of(const struct usti_deflate *s, unsigned dist)
{
    unsigned d = dist - 1u;
    return d < 256u ? s->dcode[d] : s->dcode[256u + (d >> 7)];
}

/* Code-length RLE of lens[0..n-1] (RFC 1951 3.2.7) into items (at most n of them):
 * 16 repeats the previous length 3..6 times, 17 and 18 give 3..10 and 11..138 zeros. */
typedef struct rle_item {
    uint8_t sym, extra;
} rle_item;

static size_t rle_lengths(const uint8_t *lens, size_t n, rle_item *items)
{
    size_t i = 0, m = 0;
    while (i < n) {
        uint8_t l = lens[i];
        size_t run = 1;
        while (i + run < n && lens[i + run] == l) {
            run++;
        }
        i += run;
        if (l == 0) {
            while (run >= 11u) {
                size_t r = run > 138u ? 138u : run;
                items[m].sym = 18;
                items[m++].extra = (uint8_t)(r - 11u);
                run -= r;
            }
            if (run >= 3u) {
                items[m].sym = 17;
                items[m++].extra = (uint8_t)(run - 3u);
                run = 0;
            }
        } else {
            items[m].sym = l;
            items[m++].extra = 0;
            run--;
            while (run >= 3u) {
                size_t r = run > 6u ? 6u : run;
                items[m].sym = 16;
                items[m++].extra = (uint8_t)(r - 3u);
                run -= r;
            }
        }
        while (run > 0) {
            items[m].sym = l;
            items[m++].extra = 0;
            run--;
        }
    }
    return m;
}

/* Bits of the block's symbols with the lengths ll, dl (extra bits included). */
static uint64_t data_bits(const struct usti_deflate *s, const uint8_t *ll, const uint8_t *dl)
{
    uint64_t bits = 0;
    unsigned i;
    for (i = 0; i < DF_L_CODES; i++) {
        bits += (uint64_t)s->freq_l[i] * (ll[i] + (i >= 257u ? len_extra[i - 257u] : 0u));
    }
    for (i = 0; i < DF_D_CODES; i++) {
        bits += (uint64_t)s->freq_d[i] * (dl[i] + dist_extra[i]);
    }
    return bits;
}

static void send_symbols(struct usti_deflate *s, const df_tree *lt, const df_tree *dt)
{
    uint32_t i;
    for (i = 0; i < s->sym_n; i++) {
        unsigned dist = s->sym_dist[i], lc = s->sym_lc[i];
        if (dist == 0) {
            put_bits(s, lt->code[lc], lt->len[lc]);
        } else {
            unsigned c = s->lcode[lc], d = dcode_of(s, dist);
            put_bits(s, lt->code[257u + c], lt->len[257u + c]);
            if (len_extra[c] != 0) {
                put_bits(s, (lc + 3u) - len_base[c], len_extra[c]);
            }
            put_bits(s, dt->code[d], dt->len[d]);
            if (dist_extra[d] != 0) {
                put_bits(s, dist - dist_base[d], dist_extra[d]);
            }
        }
    }
    put_bits(s, lt->code[256], lt->len[256]);
}

/* Ends the current block: the cheapest of stored (when its bytes are still in the
 * window), fixed and dynamic Huffman. */
static void flush_block(struct usti_deflate *s, bool last)
{
    rle_item items[DF_L_CODES + DF_D_CODES];
    uint8_t lens[DF_L_CODES + DF_D_CODES], fl[DF_L_CODES], fd[DF_D_CODES];
    uint32_t bl_freq[DF_BL_CODES];
    unsigned hlit = 257, hdist = 1, hclen = 4, i;
    size_t nitems, stored_len;
    uint64_t dyn, fix, stored = UINT64_MAX;
    /* A pending literal (lazy evaluation) belongs to the next block. */
    uint32_t end = s->strstart - (s->match_available ? 1u : 0u);
    bool can_store = s->block_start >= 0;
    stored_len = can_store ? (size_t)((long)end - s->block_start) : 0;
    s->freq_l[256] = 1;

    tree_build(s, s->freq_l, DF_L_CODES, DF_MAX_BITS, &s->lt);
    tree_build(s, s->freq_d, DF_D_CODES, DF_MAX_BITS, &s->dt);
    for (i = DF_L_CODES; i > 257u; i--) {
        if (s->lt.len[i - 1u] != 0) {
            break;
        }
    }
    hlit = i;
    for (i = DF_D_CODES; i > 1u; i--) {
        if (s->dt.len[i - 1u] != 0) {
            break;
        }
    }
    hdist = i;
    memcpy(lens, s->lt.len, hlit);
    memcpy(lens + hlit, s->dt.len, hdist);
    nitems = rle_lengths(lens, hlit + hdist, items);
    memset(bl_freq, 0, sizeof bl_freq);
    for (i = 0; i < nitems; i++) {
        bl_freq[items[i].sym]++;
    }
    tree_build(s, bl_freq, DF_BL_CODES, DF_MAX_BL_BITS, &s->bt);
    for (i = DF_BL_CODES; i > 4u; i--) {
        if (s->bt.len[bl_order[i - 1u]] != 0) {
            break;
        }
    }
    hclen = i;
    dyn = 3u + 14u + 3u * hclen;
    for (i = 0; i < nitems; i++) {
        unsigned sy = items[i].sym;
        dyn += s->bt.len[sy] + (sy == 16 ? 2u : sy == 17 ? 3u : sy == 18 ? 7u : 0u);
    }
    dyn += data_bits(s, s->lt.len, s->dt.len);

    for (i = 0; i < DF_L_CODES; i++) {
        fl[i] = (uint8_t)(i < 144u ? 8 : i < 256u ? 9 : i < 280u ? 7 : 8);
    }
    memset(fd, 5, sizeof fd);
    fix = 3u + data_bits(s, fl, fd);
    if (can_store) {
        size_t pieces = stored_len / 65535u + 1u;
        stored = (uint64_t)pieces * (3u + 7u + 32u) + 8u * (uint64_t)stored_len;
    }

    if (s->level == 0 || (stored <= fix && stored <= dyn)) {
        UST_ASSERT(can_store);
        const uint8_t *p = s->win + s->block_start;
        size_t left = stored_len;
        do {
            size_t len = left > 65535u ? 65535u : left, k;
            bool fin = last && len == left;
            put_bits(s, fin ? 1u : 0u, 3); /* BFINAL, BTYPE 00 */
            put_align(s);
            put_bits(s, (uint32_t)len & 0xFFFFu, 16);
            put_bits(s, (uint32_t)~len & 0xFFFFu, 16);
            for (k = 0; k < len;) {
                size_t room = DF_OUT - s->out_n, c = len - k < room ? len - k : room;
                memcpy(s->out + s->out_n, p + k, c);
                s->out_n += c;
                k += c;
                if (s->out_n == DF_OUT) {
                    df_out_flush(s);
                }
            }
            p += len;
            left -= len;
        } while (left > 0);
    } else if (fix <= dyn) {
        df_tree *ft = &s->lt, *fdt = &s->dt;
        memcpy(ft->len, fl, DF_L_CODES);
        tree_codes(ft, DF_L_CODES);
        memset(fdt->len, 0, DF_L_CODES);
        memcpy(fdt->len, fd, DF_D_CODES);
        tree_codes(fdt, DF_D_CODES);
        put_bits(s, (last ? 1u : 0u) | (1u << 1), 3);
        send_symbols(s, ft, fdt);
    } else {
        put_bits(s, (last ? 1u : 0u) | (2u << 1), 3);
        put_bits(s, hlit - 257u, 5);
        put_bits(s, hdist - 1u, 5);
        put_bits(s, hclen - 4u, 4);
        for (i = 0; i < hclen; i++) {
            put_bits(s, s->bt.len[bl_order[i]], 3);
        }
        for (i = 0; i < nitems; i++) {
            unsigned sy = items[i].sym;
            put_bits(s, s->bt.code[sy], s->bt.len[sy]);
            if (sy >= 16u) {
                put_bits(s, items[i].extra, sy == 16 ? 2u : sy == 17 ? 3u : 7u);
            }
        }
        send_symbols(s, &s->lt, &s->dt);
    }
    memset(s->freq_l, 0, sizeof s->freq_l);
    memset(s->freq_d, 0, sizeof s->freq_d);
    s->sym_n = 0;
    s->block_start = (long)end;
}

/* ---- LZ77 ------------------------------------------------------------------------------ */

static unsigned hash3(const uint8_t *p)
{
    return (((unsigned)p[0] << 10) ^ ((unsigned)p[1] << 5) ^ (unsigned)p[2]) & DF_HMASK;
}

/* Inserts the string at window position pos (3 bytes available); returns the previous
 * head of its chain (0 = none). */
static unsigned insert_string(struct usti_deflate *s, uint32_t pos)
{
    unsigned h = hash3(s->win + pos), old = s->head[h];
    s->prev[pos & DF_WMASK] = (uint16_t)old;
    s->head[h] = (uint16_t)pos;
    return old;
}

/* Longest match for the string at strstart along the chain from cur, longer than
 * prev_length; sets match_start when one is found. */
static uint32_t longest_match(struct usti_deflate *s, unsigned cur)
{
    const uint8_t *scan = s->win + s->strstart;
    unsigned chain = s->cfg.chain, best = s->prev_length;
    unsigned maxlen = s->lookahead < DF_MAX_MATCH ? s->lookahead : DF_MAX_MATCH;
    unsigned nice = s->cfg.nice < maxlen ? s->cfg.nice : maxlen;
    unsigned limit = s->strstart > DF_MAX_DIST ? s->strstart - DF_MAX_DIST : 0;
    if (best >= maxlen) {
        return best;
    }
    if (s->prev_length >= s->cfg.good) {
        chain >>= 2;
    }
    do {
        const uint8_t *m = s->win + cur;
        unsigned len;
        if (m[best] != scan[best] || m[best - 1u] != scan[best - 1u] || m[0] != scan[0] ||
            m[1] != scan[1]) {
            continue;
        }
        len = 2;
        while (len < maxlen && m[len] == scan[len]) {
            len++;
        }
        if (len > best) {
            s->match_start = cur;
            best = len;
            if (len >= nice) {
                break;
            }
        }
    } while ((cur = s->prev[cur & DF_WMASK]) > limit && --chain != 0);
    return best;
}

static void tally_lit(struct usti_deflate *s, unsigned c)
{
    s->sym_lc[s->sym_n] = (uint8_t)c;
    s->sym_dist[s->sym_n] = 0;
    s->sym_n++;
    s->freq_l[c]++;
}

static void tally_match(struct usti_deflate *s, unsigned dist, unsigned len)
{
    unsigned lc = len - DF_MIN_MATCH;
    UST_ASSERT(dist >= 1u && dist <= DF_WSIZE && len >= DF_MIN_MATCH && len <= DF_MAX_MATCH);
    s->sym_lc[s->sym_n] = (uint8_t)lc;
    s->sym_dist[s->sym_n] = (uint16_t)dist;
    s->sym_n++;
    s->freq_l[257u + s->lcode[lc]]++;
    s->freq_d[dcode_of(s, dist)]++;
}

/* Moves the upper half of the window down (positions drop by DF_WSIZE). */
static void slide(struct usti_deflate *s)
{
    unsigned i;
    memcpy(s->win, s->win + DF_WSIZE, DF_WSIZE);
    s->strstart -= DF_WSIZE;
    /* Modulo 2^32 like zlib: a match start just below the slid-out half still gives
     * its distance by unsigned subtraction. */
    s->match_start -= DF_WSIZE;
    s->prev_match -= DF_WSIZE;
    s->block_start -= (long)DF_WSIZE;
    for (i = 0; i < DF_HSIZE; i++) {
        unsigned v = s->head[i];
        s->head[i] = (uint16_t)(v >= DF_WSIZE ? v - DF_WSIZE : 0u);
    }
    for (i = 0; i < DF_WSIZE; i++) {
        unsigned v = s->prev[i];
        s->prev[i] = (uint16_t)(v >= DF_WSIZE ? v - DF_WSIZE : 0u);
    }
}

/* Level 0: every byte is a literal of a stored block (blocks end at a full buffer or a
 * slide, while their bytes are still in the window). */
static void compress_stored(struct usti_deflate *s)
{
    s->strstart += s->lookahead;
    s->lookahead = 0;
}

/* Lazy evaluation (zlib's deflate_slow): a match found at strstart is kept back one
 * position to see whether the next position starts a longer one. Runs while the
 * lookahead holds a full match, or to the end when `finish`. */
static void compress_lazy(struct usti_deflate *s, bool finish)
{
    while (s->lookahead >= DF_MIN_LOOKAHEAD || (finish && s->lookahead > 0)) {
        unsigned hash_head = 0;
        if (s->lookahead >= DF_MIN_MATCH) {
            hash_head = insert_string(s, s->strstart);
        }
        s->prev_length = s->match_length;
        s->prev_match = s->match_start;
        s->match_length = DF_MIN_MATCH - 1u;
        if (hash_head != 0 && s->prev_length < s->cfg.lazy &&
            s->strstart - hash_head <= DF_MAX_DIST) {
            s->match_length = longest_match(s, hash_head);
            if (s->match_length == DF_MIN_MATCH &&
                s->strstart - s->match_start > DF_TOO_FAR) {
                s->match_length = DF_MIN_MATCH - 1u;
            }
        }
        if (s->prev_length >= DF_MIN_MATCH && s->match_length <= s->prev_length) {
            uint32_t max_insert = s->strstart + s->lookahead - DF_MIN_MATCH;
            unsigned n = s->prev_length - 2u;
            tally_match(s, s->strstart - 1u - s->prev_match, s->prev_length);
            s->lookahead -= s->prev_length - 1u;
            while (n-- > 0) {
                if (++s->strstart <= max_insert) {
                    (void)insert_string(s, s->strstart);
                }
            }
            s->match_available = false;
            s->match_length = DF_MIN_MATCH - 1u;
            s->strstart++;
        } else if (s->match_available) {
            tally_lit(s, s->win[s->strstart - 1u]);
            s->strstart++;
            s->lookahead--;
        } else {
            s->match_available = true;
            s->strstart++;
            s->lookahead--;
        }
        if (s->sym_n >= DF_SYMS - 1u) {
            flush_block(s, false);
        }
    }
    if (finish && s->match_available) {
        tally_lit(s, s->win[s->strstart - 1u]);
        s->match_available = false;
    }
}

/* ---- API ----------------------------------------------------------------------------- */

size_t ust_deflate_scratch_size(void)
{
    return ust_arena_cost(sizeof(struct usti_deflate)) + ust_arena_cost(2u * DF_WSIZE) +
           ust_arena_cost(DF_HSIZE * sizeof(uint16_t)) +
           ust_arena_cost(DF_WSIZE * sizeof(uint16_t)) + ust_arena_cost(DF_SYMS) +
           ust_arena_cost(DF_SYMS * sizeof(uint16_t)) + ust_arena_cost(DF_OUT);
}

ust_status ust_deflate_begin(ust_deflate *z, int level, bool zlib, ust_write_fn write,
                             void *ctx, ust_arena *scratch)
{
    ust_arena_mark m;
    struct usti_deflate *s;
    unsigned c, i;
    UST_ASSERT(z != NULL && scratch != NULL);
    if (write == NULL || level < 0 || level > 9) {
        return UST_EINVAL;
    }
    m = ust_arena_save(scratch);
    s = UST_NEW(scratch, struct usti_deflate, 1);
    if (s != NULL) {
        memset(s, 0, sizeof *s);
        s->win = (uint8_t *)ust_arena_alloc(scratch, 2u * DF_WSIZE);
        s->head = UST_NEW(scratch, uint16_t, DF_HSIZE);
        s->prev = UST_NEW(scratch, uint16_t, DF_WSIZE);
        s->sym_lc = (uint8_t *)ust_arena_alloc(scratch, DF_SYMS);
        s->sym_dist = UST_NEW(scratch, uint16_t, DF_SYMS);
        s->out = (uint8_t *)ust_arena_alloc(scratch, DF_OUT);
    }
    if (s == NULL || s->win == NULL || s->head == NULL || s->prev == NULL ||
        s->sym_lc == NULL || s->sym_dist == NULL || s->out == NULL) {
        ust_arena_restore(scratch, m);
        return UST_ENOMEM;
    }
    s->write = write;
    s->ctx = ctx;
    s->st = UST_OK;
    s->level = level;
    s->cfg = df_levels[level];
    s->zlib = zlib;
    s->adler = 1;
    s->scratch = scratch;
    s->mark = m;
    s->match_length = s->prev_length = DF_MIN_MATCH - 1u;
    memset(s->head, 0, DF_HSIZE * sizeof(uint16_t));
    memset(s->prev, 0, DF_WSIZE * sizeof(uint16_t));
    for (c = 0; c < 28u; c++) {
        for (i = (unsigned)len_base[c] - 3u; i < (unsigned)len_base[c + 1u] - 3u; i++) {
            s->lcode[i] = (uint8_t)c;
        }
    }
    s->lcode[255] = 28; /* length 258 has its own code (285), not 284 with extra 31 */
    for (c = 0; c < 30u; c++) {
        unsigned lo = (unsigned)dist_base[c] - 1u;
        unsigned hi = lo + (1u << dist_extra[c]);
        for (i = lo; i < hi; i++) {
            if (i < 256u) {
                s->dcode[i] = (uint8_t)c;
            } else if ((i & 127u) == 0) {
                s->dcode[256u + (i >> 7)] = (uint8_t)c;
            }
        }
    }
    if (zlib) {
        /* CMF 0x78 (deflate, 32 KiB window); FLG with FLEVEL by level and FCHECK so that
         * CMF FLG is a multiple of 31. */
        static const uint8_t flg[4] = {0x01, 0x5E, 0x9C, 0xDA};
        df_out_byte(s, 0x78);
        df_out_byte(s, flg[level == 0 ? 0 : level < 6 ? 1 : level == 6 ? 2 : 3]);
    }
    z->s = s;
    return UST_OK;
}

ust_status ust_deflate_write(ust_deflate *z, const void *data, size_t n)
{
    struct usti_deflate *s;
    const uint8_t *p = (const uint8_t *)data;
    UST_ASSERT(z != NULL && z->s != NULL);
    s = z->s;
    if (s->done) {
        return UST_EINVAL;
    }
    if (s->zlib && n > 0) {
        s->adler = ust_adler32(s->adler, p, n);
    }
    while (n > 0 && s->st == UST_OK) {
        uint32_t room;
        size_t k;
        if (s->strstart >= DF_WSIZE + DF_MAX_DIST) {
            if (s->level == 0 && s->block_start < (long)DF_WSIZE) {
                flush_block(s, false); /* the stored bytes would slide out */
            }
            slide(s);
        }
        room = 2u * DF_WSIZE - (s->strstart + s->lookahead);
        k = n < room ? n : room;
        memcpy(s->win + s->strstart + s->lookahead, p, k);
        s->lookahead += (uint32_t)k;
        p += k;
        n -= k;
        if (s->level == 0) {
            compress_stored(s);
        } else {
            compress_lazy(s, false);
        }
    }
    return s->st;
}

ust_status ust_deflate_end(ust_deflate *z)
{
    struct usti_deflate *s;
    ust_status st;
    UST_ASSERT(z != NULL && z->s != NULL);
    s = z->s;
    if (!s->done) {
        s->done = true;
        if (s->st == UST_OK) {
            if (s->level == 0) {
                compress_stored(s);
            } else {
                compress_lazy(s, true);
            }
            flush_block(s, true);
            put_align(s);
            if (s->zlib) {
                df_out_byte(s, (s->adler >> 24) & 0xFFu);
                df_out_byte(s, (s->adler >> 16) & 0xFFu);
                df_out_byte(s, (s->adler >> 8) & 0xFFu);
                df_out_byte(s, s->adler & 0xFFu);
            }
            df_out_flush(s);
        }
    }
    st = s->st;
    ust_arena_restore(s->scratch, s->mark);
    z->s = NULL;
    return st;
}
