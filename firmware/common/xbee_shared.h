/* What firmware using the XBee link (xbee_demo, slam) and the VP exchange through memory, as C
 * structs both compile alike (4- and 8-byte fields only, 8-byte ones naturally aligned).
 * - `xbee_link_params`: the VP fills this ELF symbol before the CPU starts (keys xbee.series,
 *   xbee.api_mode, xbee.baud, the PC module's address), so one firmware serves every setting.
 * - `xbee_telemetry_report`: the firmware's telemetry counters; the VP reads it when the run ends
 *   for the report's `xbee.telemetry`. */
#ifndef XBEE_SHARED_H
#define XBEE_SHARED_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define XBEE_LINK_PARAMS_MAGIC 0x58424C50u     /* "XBLP": the VP filled the block */
#define XBEE_TELEMETRY_REPORT_MAGIC 0x58425452u /* "XBTR" */

struct xbee_link_params {
    uint32_t magic;
    uint32_t enabled;      /* 0: no link in this run (the firmware does not touch xbee_uart) */
    uint32_t series;       /* 1 or 2 */
    uint32_t api_mode;     /* 1 or 2 */
    uint32_t baud;         /* serial rate of both modules */
    uint32_t max_payload;  /* RF payload limit of the series (the firmware also asks NP) */
    uint64_t pc_address64; /* destination of telemetry: the PC module's SH:SL */
    uint32_t run_ms;       /* xbee_demo: how long it serves the link before it exits (0 = forever) */
    uint32_t reserved;
};

struct xbee_telemetry_report {
    uint32_t magic;
    uint32_t protocol_version;
    uint32_t max_payload;          /* NP as the module answered (or the params' value) */
    uint32_t messages_sent, payload_bytes_sent, wire_bytes_sent;
    uint32_t messages_dropped, bytes_dropped, updates_coalesced;
    uint32_t tx_status_ok, tx_status_failed, tx_retries;
    uint32_t rx_frames, rx_bad_checksum, rx_bad_length, rx_requests, rx_bad_requests;
    uint32_t images_sent, image_requests;
    uint32_t last_image_bytes, last_image_chunks, last_image_format, last_image_scale_shift, last_image_camera;
    uint32_t reserved;
    uint64_t first_message_ns, last_status_ns; /* first message queued, last TX status seen */
    uint64_t last_image_first_chunk_ns;        /* first chunk of the last transfer queued */
    uint64_t last_image_done_ns;               /* TX status of its last message seen */
};

#ifdef __cplusplus
}
#endif

#endif
