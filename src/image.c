/* RGB8 images, checksums (FNV-1a, CRC-32, Adler-32), and the PPM and PNG encoders.
 * SPDX-License-Identifier: MIT
 *
 * References: Netpbm PPM format (P6); PNG specification, 2nd ed. (W3C 2003) sections
 * 5 (chunks, CRC-32), 9 (filter type 0) and 10 (zlib); RFC 1950 (zlib, Adler-32) and
 * RFC 1951 section 3.2.4 (stored blocks); PNG section 12.8 (filter selection by the
 * minimum sum of absolute differences); FNV-1a from Fowler, Noll and Vo.
 * Complexity: every encoder is one pass over the pixels, O(w h) time and O(1) memory;
 * the PNG checksums cost one table lookup (CRC) and two additions (Adler) per byte.
 */
#include "ust_internal.h"
#include "ust_image.h"

/* ---- Images ------------------------------------------------------------------------ */

size_t ust_image_bytes(uint32_t w, uint32_t h)
{
    if (w == 0 || h == 0 || w > UST_IMAGE_DIM_MAX || h > UST_IMAGE_DIM_MAX) {
        return 0;
    }
    /* Below 2^31 by the UST_IMAGE_DIM_MAX bound, so no overflow even in 32 bits. */
    return (size_t)w * (size_t)h * 3u;
}

ust_status ust_image_init(ust_image *img, uint32_t w, uint32_t h, void *buf, size_t size)
{
    size_t need = ust_image_bytes(w, h);
    UST_ASSERT(img != NULL);
    if (need == 0 || buf == NULL) {
        return UST_EINVAL;
    }
    if (size < need) {
        return UST_ENOMEM;
    }
    img->w = w;
    img->h = h;
    img->px = (uint8_t *)buf;
    return UST_OK;
}

ust_status ust_image_alloc(ust_image *img, uint32_t w, uint32_t h, ust_rgb fill,
                           ust_arena *out)
{
    size_t need = ust_image_bytes(w, h);
    ust_image tmp;
    void *buf;
    UST_ASSERT(img != NULL && out != NULL);
    if (need == 0) {
        return UST_EINVAL;
    }
    buf = ust_arena_alloc(out, need);
    if (buf == NULL) {
        return UST_ENOMEM;
    }
    tmp.w = w;
    tmp.h = h;
    tmp.px = (uint8_t *)buf;
    ust_image_fill(&tmp, fill);
    *img = tmp;
    return UST_OK;
}

void ust_image_fill(ust_image *img, ust_rgb c)
{
    size_t n = (size_t)img->w * img->h, i;
    uint8_t *p = img->px;
    if (c.r == c.g && c.g == c.b) {
        memset(p, c.r, n * 3u);
        return;
    }
    for (i = 0; i < n; i++) {
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
        p += 3;
    }
}

ust_rgb ust_image_get(const ust_image *img, uint32_t x, uint32_t y)
{
    ust_rgb c = {0, 0, 0};
    if (x < img->w && y < img->h) {
        const uint8_t *p = img->px + 3u * ((size_t)y * img->w + x);
        c.r = p[0];
        c.g = p[1];
        c.b = p[2];
    }
    return c;
}

void ust_image_set(ust_image *img, uint32_t x, uint32_t y, ust_rgb c)
{
    if (x < img->w && y < img->h) {
        uint8_t *p = img->px + 3u * ((size_t)y * img->w + x);
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
    }
}

/* ---- Checksums --------------------------------------------------------------------- */

uint32_t ust_fnv1a32(uint32_t h, const void *p, size_t n)
{
    const uint8_t *b = (const uint8_t *)p;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= b[i];
        h *= 16777619u; /* the FNV 32-bit prime */
    }
    return h;
}

uint32_t ust_image_hash(const ust_image *img)
{
    return ust_fnv1a32(UST_FNV1A32_INIT, img->px, (size_t)img->w * img->h * 3u);
}

/* CRC-32 table of the reflected polynomial 0xEDB88320 (PNG spec, annex D), generated
 * offline by the bit-wise loop c = c & 1 ? 0xEDB88320 ^ (c >> 1) : c >> 1, 8 times. */
static const uint32_t crc_table[256] = {
    0x00000000u, 0x77073096u, 0xEE0E612Cu, 0x990951BAu, 0x076DC419u, 0x706AF48Fu,
    0xE963A535u, 0x9E6495A3u, 0x0EDB8832u, 0x79DCB8A4u, 0xE0D5E91Eu, 0x97D2D988u,
    0x09B64C2Bu, 0x7EB17CBDu, 0xE7B82D07u, 0x90BF1D91u, 0x1DB71064u, 0x6AB020F2u,
    0xF3B97148u, 0x84BE41DEu, 0x1ADAD47Du, 0x6DDDE4EBu, 0xF4D4B551u, 0x83D385C7u,
    0x136C9856u, 0x646BA8C0u, 0xFD62F97Au, 0x8A65C9ECu, 0x14015C4Fu, 0x63066CD9u,
    0xFA0F3D63u, 0x8D080DF5u, 0x3B6E20C8u, 0x4C69105Eu, 0xD56041E4u, 0xA2677172u,
    0x3C03E4D1u, 0x4B04D447u, 0xD20D85FDu, 0xA50AB56Bu, 0x35B5A8FAu, 0x42B2986Cu,
    0xDBBBC9D6u, 0xACBCF940u, 0x32D86CE3u, 0x45DF5C75u, 0xDCD60DCFu, 0xABD13D59u,
    0x26D930ACu, 0x51DE003Au, 0xC8D75180u, 0xBFD06116u, 0x21B4F4B5u, 0x56B3C423u,
    0xCFBA9599u, 0xB8BDA50Fu, 0x2802B89Eu, 0x5F058808u, 0xC60CD9B2u, 0xB10BE924u,
    0x2F6F7C87u, 0x58684C11u, 0xC1611DABu, 0xB6662D3Du, 0x76DC4190u, 0x01DB7106u,
    0x98D220BCu, 0xEFD5102Au, 0x71B18589u, 0x06B6B51Fu, 0x9FBFE4A5u, 0xE8B8D433u,
    0x7807C9A2u, 0x0F00F934u, 0x9609A88Eu, 0xE10E9818u, 0x7F6A0DBBu, 0x086D3D2Du,
    0x91646C97u, 0xE6635C01u, 0x6B6B51F4u, 0x1C6C6162u, 0x856530D8u, 0xF262004Eu,
    0x6C0695EDu, 0x1B01A57Bu, 0x8208F4C1u, 0xF50FC457u, 0x65B0D9C6u, 0x12B7E950u,
    0x8BBEB8EAu, 0xFCB9887Cu, 0x62DD1DDFu, 0x15DA2D49u, 0x8CD37CF3u, 0xFBD44C65u,
    0x4DB26158u, 0x3AB551CEu, 0xA3BC0074u, 0xD4BB30E2u, 0x4ADFA541u, 0x3DD895D7u,
    0xA4D1C46Du, 0xD3D6F4FBu, 0x4369E96Au, 0x346ED9FCu, 0xAD678846u, 0xDA60B8D0u,
    0x44042D73u, 0x33031DE5u, 0xAA0A4C5Fu, 0xDD0D7CC9u, 0x5005713Cu, 0x270241AAu,
    0xBE0B1010u, 0xC90C2086u, 0x5768B525u, 0x206F85B3u, 0xB966D409u, 0xCE61E49Fu,
    0x5EDEF90Eu, 0x29D9C998u, 0xB0D09822u, 0xC7D7A8B4u, 0x59B33D17u, 0x2EB40D81u,
    0xB7BD5C3Bu, 0xC0BA6CADu, 0xEDB88320u, 0x9ABFB3B6u, 0x03B6E20Cu, 0x74B1D29Au,
    0xEAD54739u, 0x9DD277AFu, 0x04DB2615u, 0x73DC1683u, 0xE3630B12u, 0x94643B84u,
    0x0D6D6A3Eu, 0x7A6A5AA8u, 0xE40ECF0Bu, 0x9309FF9Du, 0x0A00AE27u, 0x7D079EB1u,
    0xF00F9344u, 0x8708A3D2u, 0x1E01F268u, 0x6906C2FEu, 0xF762575Du, 0x806567CBu,
    0x196C3671u, 0x6E6B06E7u, 0xFED41B76u, 0x89D32BE0u, 0x10DA7A5Au, 0x67DD4ACCu,
    0xF9B9DF6Fu, 0x8EBEEFF9u, 0x17B7BE43u, 0x60B08ED5u, 0xD6D6A3E8u, 0xA1D1937Eu,
    0x38D8C2C4u, 0x4FDFF252u, 0xD1BB67F1u, 0xA6BC5767u, 0x3FB506DDu, 0x48B2364Bu,
    0xD80D2BDAu, 0xAF0A1B4Cu, 0x36034AF6u, 0x41047A60u, 0xDF60EFC3u, 0xA867DF55u,
    0x316E8EEFu, 0x4669BE79u, 0xCB61B38Cu, 0xBC66831Au, 0x256FD2A0u, 0x5268E236u,
    0xCC0C7795u, 0xBB0B4703u, 0x220216B9u, 0x5505262Fu, 0xC5BA3BBEu, 0xB2BD0B28u,
    0x2BB45A92u, 0x5CB36A04u, 0xC2D7FFA7u, 0xB5D0CF31u, 0x2CD99E8Bu, 0x5BDEAE1Du,
    0x9B64C2B0u, 0xEC63F226u, 0x756AA39Cu, 0x026D930Au, 0x9C0906A9u, 0xEB0E363Fu,
    0x72076785u, 0x05005713u, 0x95BF4A82u, 0xE2B87A14u, 0x7BB12BAEu, 0x0CB61B38u,
    0x92D28E9Bu, 0xE5D5BE0Du, 0x7CDCEFB7u, 0x0BDBDF21u, 0x86D3D2D4u, 0xF1D4E242u,
    0x68DDB3F8u, 0x1FDA836Eu, 0x81BE16CDu, 0xF6B9265Bu, 0x6FB077E1u, 0x18B74777u,
    0x88085AE6u, 0xFF0F6A70u, 0x66063BCAu, 0x11010B5Cu, 0x8F659EFFu, 0xF862AE69u,
    0x616BFFD3u, 0x166CCF45u, 0xA00AE278u, 0xD70DD2EEu, 0x4E048354u, 0x3903B3C2u,
    0xA7672661u, 0xD06016F7u, 0x4969474Du, 0x3E6E77DBu, 0xAED16A4Au, 0xD9D65ADCu,
    0x40DF0B66u, 0x37D83BF0u, 0xA9BCAE53u, 0xDEBB9EC5u, 0x47B2CF7Fu, 0x30B5FFE9u,
    0xBDBDF21Cu, 0xCABAC28Au, 0x53B39330u, 0x24B4A3A6u, 0xBAD03605u, 0xCDD70693u,
    0x54DE5729u, 0x23D967BFu, 0xB3667A2Eu, 0xC4614AB8u, 0x5D681B02u, 0x2A6F2B94u,
    0xB40BBE37u, 0xC30C8EA1u, 0x5A05DF1Bu, 0x2D02EF8Du,
};

uint32_t ust_crc32(uint32_t crc, const void *p, size_t n)
{
    const uint8_t *b = (const uint8_t *)p;
    size_t i;
    crc = ~crc;
    for (i = 0; i < n; i++) {
        crc = crc_table[(crc ^ b[i]) & 0xFFu] ^ (crc >> 8);
    }
    return ~crc;
}

/* ---- A small buffered output with running checksums -------------------------------- */

typedef struct enc_out {
    ust_write_fn write;
    void *ctx;
    ust_status st;
    uint32_t crc;      /* running CRC-32 of the current PNG chunk */
    uint32_t adler;    /* running Adler-32 of the zlib payload */
    bool in_zlib;      /* bytes count towards adler */
    size_t n;
    uint8_t buf[256];
} enc_out;

static void enc_init(enc_out *o, ust_write_fn write, void *ctx)
{
    o->write = write;
    o->ctx = ctx;
    o->st = UST_OK;
    o->crc = 0;
    o->adler = 1;
    o->in_zlib = false;
    o->n = 0;
}

static void enc_flush(enc_out *o)
{
    if (o->st == UST_OK && o->n > 0) {
        o->st = o->write(o->ctx, o->buf, o->n);
    }
    o->n = 0;
}

/* Appends p[0..n-1]: small pieces are gathered in buf, large ones go straight through. */
static void enc_bytes(enc_out *o, const void *p, size_t n)
{
    if (o->st != UST_OK || n == 0) {
        return;
    }
    o->crc = ust_crc32(o->crc, p, n);
    if (o->in_zlib) {
        o->adler = ust_adler32(o->adler, p, n);
    }
    if (n <= sizeof o->buf - o->n) {
        memcpy(o->buf + o->n, p, n);
        o->n += n;
        return;
    }
    enc_flush(o);
    if (o->st == UST_OK) {
        o->st = o->write(o->ctx, p, n);
    }
}

static void enc_byte(enc_out *o, unsigned v)
{
    uint8_t b = (uint8_t)(v & 0xFFu);
    enc_bytes(o, &b, 1);
}

static void enc_be32(enc_out *o, uint32_t v)
{
    uint8_t b[4];
    b[0] = (uint8_t)(v >> 24);
    b[1] = (uint8_t)(v >> 16);
    b[2] = (uint8_t)(v >> 8);
    b[3] = (uint8_t)v;
    enc_bytes(o, b, 4);
}

static void enc_le16(enc_out *o, unsigned v)
{
    uint8_t b[2];
    b[0] = (uint8_t)(v & 0xFFu);
    b[1] = (uint8_t)((v >> 8) & 0xFFu);
    enc_bytes(o, b, 2);
}

static bool image_ok(const ust_image *img)
{
    return img != NULL && img->px != NULL && ust_image_bytes(img->w, img->h) != 0;
}

/* ---- PPM --------------------------------------------------------------------------- */

/* Decimal digits of v (v < 10^10) into d, returning their count. */
static size_t put_decimal(char *d, uint32_t v)
{
    char tmp[10];
    size_t n = 0, i;
    do {
        tmp[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v > 0);
    for (i = 0; i < n; i++) {
        d[i] = tmp[n - 1 - i];
    }
    return n;
}

static size_t ppm_header(char hdr[32], uint32_t w, uint32_t h)
{
    size_t n = 0;
    hdr[n++] = 'P';
    hdr[n++] = '6';
    hdr[n++] = '\n';
    n += put_decimal(hdr + n, w);
    hdr[n++] = ' ';
    n += put_decimal(hdr + n, h);
    memcpy(hdr + n, "\n255\n", 5);
    return n + 5;
}

size_t ust_ppm_size(uint32_t w, uint32_t h)
{
    char hdr[32];
    size_t px = ust_image_bytes(w, h);
    return px == 0 ? 0 : px + ppm_header(hdr, w, h);
}

ust_status ust_ppm_write(const ust_image *img, ust_write_fn w, void *ctx)
{
    char hdr[32];
    size_t n, row = 0;
    ust_status st;
    if (!image_ok(img) || w == NULL) {
        return UST_EINVAL;
    }
    n = ppm_header(hdr, img->w, img->h);
    st = w(ctx, hdr, n);
    for (row = 0; st == UST_OK && row < img->h; row++) {
        st = w(ctx, img->px + row * img->w * 3u, (size_t)img->w * 3u);
    }
    return st;
}

/* ---- PNG --------------------------------------------------------------------------- */

#define PNG_STORED_MAX 65535u /* RFC 1951: LEN is 16 bits */
static const char png_software[] = "Software\0unstamp";

/* Bytes of the zlib stream: 2 header, 5 per stored block, the raw data, 4 Adler. */
static size_t png_zlib_size(uint32_t w, uint32_t h)
{
    size_t raw = (size_t)h * ((size_t)w * 3u + 1u);
    size_t blocks = (raw + PNG_STORED_MAX - 1u) / PNG_STORED_MAX;
    return 2u + raw + 5u * blocks + 4u;
}

size_t ust_png_size(uint32_t w, uint32_t h)
{
    if (ust_image_bytes(w, h) == 0) {
        return 0;
    }
    /* signature 8; each chunk 12 + data: IHDR 13, IDAT, tEXt, IEND 0 */
    return 8u + (12u + 13u) + (12u + png_zlib_size(w, h)) +
           (12u + (sizeof png_software - 1u)) + 12u;
}

static void png_chunk_begin(enc_out *o, uint32_t len, const char type[4])
{
    enc_be32(o, len);
    o->crc = 0; /* the CRC covers the type and the data, not the length */
    enc_bytes(o, type, 4);
}

static void png_chunk_end(enc_out *o)
{
    enc_be32(o, o->crc);
}

/* The signature and the IHDR chunk (8-bit RGB, deflate, filter method 0, no interlace). */
static void png_head(enc_out *o, const ust_image *img)
{
    static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    enc_bytes(o, sig, sizeof sig);
    png_chunk_begin(o, 13, "IHDR");
    enc_be32(o, img->w);
    enc_be32(o, img->h);
    enc_byte(o, 8); /* bit depth */
    enc_byte(o, 2); /* colour type: RGB */
    enc_byte(o, 0); /* compression: deflate */
    enc_byte(o, 0); /* filter method 0 */
    enc_byte(o, 0); /* no interlace */
    png_chunk_end(o);
}

/* The tEXt "Software" chunk and IEND; flushes the output. */
static void png_tail(enc_out *o)
{
    png_chunk_begin(o, (uint32_t)(sizeof png_software - 1u), "tEXt");
    enc_bytes(o, png_software, sizeof png_software - 1u);
    png_chunk_end(o);
    png_chunk_begin(o, 0, "IEND");
    png_chunk_end(o);
    enc_flush(o);
}

ust_status ust_png_write(const ust_image *img, ust_write_fn w, void *ctx)
{
    enc_out o;
    size_t raw, block_left = 0, row_bytes;
    uint32_t y;
    if (!image_ok(img) || w == NULL) {
        return UST_EINVAL;
    }
    enc_init(&o, w, ctx);
    png_head(&o, img);

    png_chunk_begin(&o, (uint32_t)png_zlib_size(img->w, img->h), "IDAT");
    /* CMF 0x78: deflate, 32 KiB window; FLG 0x01: no dictionary, level 0, and
     * (0x78 * 256 + 0x01) % 31 == 0 as RFC 1950 requires. */
    enc_byte(&o, 0x78);
    enc_byte(&o, 0x01);
    o.in_zlib = true;
    o.adler = 1;
    row_bytes = (size_t)img->w * 3u;
    raw = (size_t)img->h * (row_bytes + 1u);
    for (y = 0; y < img->h; y++) {
        const uint8_t *row = img->px + (size_t)y * row_bytes;
        size_t done = 0;
        /* The row's filter byte, then its pixels, split at stored-block boundaries. */
        while (done < row_bytes + 1u) {
            size_t k;
            if (block_left == 0) {
                size_t len = raw < PNG_STORED_MAX ? raw : PNG_STORED_MAX;
                bool final = raw == len;
                o.in_zlib = false; /* block headers are not payload for Adler-32 */
                enc_byte(&o, final ? 1u : 0u);
                enc_le16(&o, (unsigned)len);
                enc_le16(&o, (unsigned)(~len & 0xFFFFu));
                o.in_zlib = true;
                block_left = len;
                raw -= len;
            }
            if (done == 0) {
                enc_byte(&o, 0); /* filter type None */
                done = 1;
                block_left--;
                continue;
            }
            k = row_bytes + 1u - done;
            if (k > block_left) {
                k = block_left;
            }
            enc_bytes(&o, row + (done - 1u), k);
            done += k;
            block_left -= k;
        }
    }
    o.in_zlib = false;
    enc_be32(&o, o.adler);
    png_chunk_end(&o);

    png_tail(&o);
    return o.st;
}

/* ---- Compressed PNG ------------------------------------------------------------------ */

/* The deflate output: each buffer it flushes becomes one IDAT chunk. */
static ust_status png_idat_write(void *ctx, const void *p, size_t n)
{
    enc_out *o = (enc_out *)ctx;
    png_chunk_begin(o, (uint32_t)n, "IDAT");
    enc_bytes(o, p, n);
    png_chunk_end(o);
    return o->st;
}

/* |v| of a byte read as two's complement. */
static unsigned abs8(unsigned v)
{
    v &= 0xFFu;
    return v < 128u ? v : 256u - v;
}

static unsigned paeth(unsigned a, unsigned b, unsigned c)
{
    int p = (int)a + (int)b - (int)c;
    int pa = p - (int)a, pb = p - (int)b, pc = p - (int)c;
    pa = pa < 0 ? -pa : pa;
    pb = pb < 0 ? -pb : pb;
    pc = pc < 0 ? -pc : pc;
    return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

/* Filters one row of nb bytes (3 per pixel) against the row above `up` (zeros for the
 * first row) into dst[0] (the filter type) and dst[1..nb]: the type whose output has the
 * smallest sum of absolute signed bytes, the lowest type on a tie. */
static void png_filter_row(const uint8_t *row, const uint8_t *up, size_t nb, uint8_t *dst)
{
    uint32_t sum[5] = {0, 0, 0, 0, 0};
    unsigned best = 0, f;
    size_t i;
    for (i = 0; i < nb; i++) {
        unsigned x = row[i], b = up[i];
        unsigned a = i >= 3u ? row[i - 3u] : 0u, c = i >= 3u ? up[i - 3u] : 0u;
        sum[0] += abs8(x);
        sum[1] += abs8(x - a);
        sum[2] += abs8(x - b);
        sum[3] += abs8(x - ((a + b) >> 1));
        sum[4] += abs8(x - paeth(a, b, c));
    }
    for (f = 1; f < 5u; f++) {
        if (sum[f] < sum[best]) {
            best = f;
        }
    }
    dst[0] = (uint8_t)best;
    for (i = 0; i < nb; i++) {
        unsigned x = row[i], b = up[i];
        unsigned a = i >= 3u ? row[i - 3u] : 0u, c = i >= 3u ? up[i - 3u] : 0u, v;
        switch (best) {
        case 0: v = x; break;
        case 1: v = x - a; break;
        case 2: v = x - b; break;
        case 3: v = x - ((a + b) >> 1); break;
        default: v = x - paeth(a, b, c); break;
        }
        dst[1u + i] = (uint8_t)v;
    }
}

size_t ust_png_scratch_size(uint32_t w)
{
    if (w == 0 || w > UST_IMAGE_DIM_MAX) {
        return 0;
    }
    return ust_deflate_scratch_size() + ust_arena_cost((size_t)w * 3u + 1u) +
           ust_arena_cost((size_t)w * 3u);
}

ust_status ust_png_write_deflate(const ust_image *img, int level, ust_write_fn w, void *ctx,
                                 ust_arena *scratch)
{
    ust_arena_mark m;
    enc_out o;
    ust_deflate z;
    uint8_t *frow, *zero;
    size_t nb;
    uint32_t y;
    ust_status st;
    UST_ASSERT(scratch != NULL);
    if (!image_ok(img) || w == NULL || level < 0 || level > 9) {
        return UST_EINVAL;
    }
    nb = (size_t)img->w * 3u;
    m = ust_arena_save(scratch);
    frow = (uint8_t *)ust_arena_alloc(scratch, nb + 1u);
    zero = (uint8_t *)ust_arena_calloc(scratch, nb, 1);
    if (frow == NULL || zero == NULL) {
        ust_arena_restore(scratch, m);
        return UST_ENOMEM;
    }
    enc_init(&o, w, ctx);
    st = ust_deflate_begin(&z, level, true, png_idat_write, &o, scratch);
    if (st != UST_OK) {
        ust_arena_restore(scratch, m);
        return st;
    }
    png_head(&o, img);
    for (y = 0; y < img->h && o.st == UST_OK; y++) {
        const uint8_t *row = img->px + (size_t)y * nb;
        png_filter_row(row, y == 0 ? zero : row - nb, nb, frow);
        if (ust_deflate_write(&z, frow, nb + 1u) != UST_OK) {
            break;
        }
    }
    st = ust_deflate_end(&z);
    if (st == UST_OK && o.st == UST_OK) {
        png_tail(&o);
    }
    ust_arena_restore(scratch, m);
    return st != UST_OK ? st : o.st;
}
