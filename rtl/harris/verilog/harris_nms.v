// Streaming non-maximum suppression over the corner map, exactly the rule of harris/ref/nms.h: an
// entry survives when it is positive and outranks every entry at Chebyshev distance < window
// (window 4..8, clipped at the frame edge). Each entry gets the key {value, ~raster_index}, which
// makes "outranks" a strict order (larger value, then earlier in raster order) and the
// neighbourhood maximum separable: a row maximum over 2*window - 1 entries, then a column maximum
// over 2*window - 1 rows of those (2*window - 2 line buffers). Out-of-frame taps are key 0, below
// every real key. An entry survives when it is its row's maximum (flag stored with the row
// maximum) and the column maximum equals that row maximum. Lag: (window - 1) * (width + 1) slots
// plus 4 cycles.
module harris_nms #(
    parameter integer MAX_WIDTH = 640,
    parameter integer ADDR_BITS = 10
) (
    input  wire        clk,
    input  wire        rst,
    input  wire        ce,
    input  wire        clear,
    input  wire [10:0] width,
    input  wire [10:0] height,
    input  wire [21:0] pixel_count,   // width * height
    input  wire [3:0]  window,        // 4..8
    input  wire [31:0] in_map,        // 0 or a positive R below 2^31
    input  wire        in_first,
    output reg         corner_valid = 1'b0,
    output reg  [10:0] corner_x = 11'd0,
    output reg  [10:0] corner_y = 11'd0,
    output reg  [31:0] corner_r = 32'd0,
    output reg         out_last = 1'b0
);
    localparam integer INDEX_BITS = 21;                 // 640 * 2047 entries fit
    localparam integer KEY_BITS = 31 + INDEX_BITS;
    localparam integer TAPS = 15;                       // 2 * 8 - 1

    /* verilator lint_off UNUSEDSIGNAL */
    wire [3:0] reach_wide = window - 4'd1;               // bit 3 is always 0 for window 4..8
    /* verilator lint_on UNUSEDSIGNAL */
    wire [2:0] reach = reach_wide[2:0];                  // window - 1: 3..7
    wire [4:0] last_tap = {1'b0, reach, 1'b0};          // taps 0..2*reach are inside the window
    wire [TAPS-1:0] tap_inside = ~({TAPS{1'b1}} << (last_tap + 5'd1));

    // ---- Row maximum ----
    wire        row_active, row_pos_valid, row_pos_first, row_pos_last;
    wire [21:0] row_in_index;
    wire [10:0] row_in_col, row_pos_x, row_pos_y;
    harris_stream_position row_position (
        .clk(clk), .rst(rst), .ce(ce), .clear(clear), .in_first(in_first),
        .width(width), .height(height), .lag({19'd0, reach}),
        .active(row_active), .in_index(row_in_index), .in_col(row_in_col),
        .out_valid(row_pos_valid), .out_first(row_pos_first), .out_last(row_pos_last),
        .out_x(row_pos_x), .out_y(row_pos_y));

    wire in_frame = row_active && (row_in_index < pixel_count);
    wire [KEY_BITS-1:0] key_in = in_frame ? {in_map[30:0], ~row_in_index[INDEX_BITS-1:0]}
                                          : {KEY_BITS{1'b0}};

    wire [KEY_BITS-1:0] row_key [0:TAPS-1];   // row_key[0] is the newest entry
    reg        centre_valid = 1'b0, centre_first = 1'b0;
    reg [10:0] centre_x = 11'd0;
    genvar t;
    generate
        for (t = 0; t < TAPS; t = t + 1) begin : row_shift
            reg [KEY_BITS-1:0] key = {KEY_BITS{1'b0}};
            if (t == 0) begin : newest
                always @(posedge clk) if (ce) key <= key_in;
            end else begin : older
                always @(posedge clk) if (ce) key <= row_key[t - 1];
            end
            assign row_key[t] = key;
        end
    endgenerate
    always @(posedge clk) if (ce) centre_x <= row_pos_x;
    always @(posedge clk) begin
        if (rst || clear) begin
            centre_valid <= 1'b0; centre_first <= 1'b0;
        end else if (ce) begin
            centre_valid <= row_pos_valid; centre_first <= row_pos_first;
        end
    end

    // Tap k lies reach - k columns right of the centre, at column base - k (base = centre + reach);
    // it counts when 0 <= base - k < width, i.e. k <= base and k > base - width. Both bounds are
    // masks over the taps (one shifter each instead of a comparator pair per tap).
    wire [11:0] row_base = {1'b0, centre_x} + {9'd0, reach};
    wire [12:0] row_base_next = {1'b0, row_base} + 13'd1;
    wire [12:0] row_excess = row_base_next - {2'b00, width};          // base + 1 - width
    wire [TAPS-1:0] row_not_left = (row_base >= 12'd14) ? {TAPS{1'b1}}
                                 : ~({TAPS{1'b1}} << (row_base[3:0] + 4'd1));
    wire [TAPS-1:0] row_not_right = (row_base_next <= {2'b00, width}) ? {TAPS{1'b1}}
                                  : (row_excess >= 13'd15) ? {TAPS{1'b0}}
                                  : ({TAPS{1'b1}} << row_excess[3:0]);
    wire [TAPS-1:0] row_counts = tap_inside & row_not_left & row_not_right;
    wire [KEY_BITS-1:0] row_chain [0:TAPS-1] /*verilator split_var*/;   // maximum over taps 0..t
    generate
        for (t = 0; t < TAPS; t = t + 1) begin : row_taps
            wire [KEY_BITS-1:0] candidate = row_counts[t] ? row_key[t] : {KEY_BITS{1'b0}};
            if (t == 0) begin : first
                assign row_chain[t] = candidate;
            end else begin : next
                assign row_chain[t] = (candidate > row_chain[t - 1]) ? candidate : row_chain[t - 1];
            end
        end
    endgenerate
    wire [KEY_BITS-1:0] row_max = row_chain[TAPS - 1];
    wire [KEY_BITS-1:0] row_centre = row_key[{1'b0, reach}];

    reg [KEY_BITS-1:0] row_max_out = {KEY_BITS{1'b0}};
    reg        row_winner = 1'b0;
    reg        row_out_first = 1'b0;
    always @(posedge clk) begin
        if (ce) begin
            row_max_out <= row_max;
            row_winner <= (row_centre == row_max) && (row_centre[KEY_BITS-1:INDEX_BITS] != 31'd0);
        end
    end
    always @(posedge clk) begin
        if (rst || clear) row_out_first <= 1'b0;
        else if (ce) row_out_first <= centre_valid && centre_first;
    end

    // ---- Column maximum over the row maxima ----
    wire        col_active, col_pos_valid, col_pos_first, col_pos_last;
    wire [21:0] col_in_index;
    wire [10:0] col_in_col, col_pos_x, col_pos_y;
    wire [21:0] col_lag = {11'd0, width} * {19'd0, reach};
    harris_stream_position col_position (
        .clk(clk), .rst(rst), .ce(ce), .clear(clear), .in_first(row_out_first),
        .width(width), .height(height), .lag(col_lag),
        .active(col_active), .in_index(col_in_index), .in_col(col_in_col),
        .out_valid(col_pos_valid), .out_first(col_pos_first), .out_last(col_pos_last),
        .out_x(col_pos_x), .out_y(col_pos_y));

    wire [(TAPS)*(KEY_BITS+1)-1:0] col_taps;
    harris_line_buffers #(.DATA_BITS(KEY_BITS + 1), .COUNT(TAPS - 1), .MAX_WIDTH(MAX_WIDTH),
                          .ADDR_BITS(ADDR_BITS)) rows (
        .clk(clk), .ce(ce), .addr(col_in_col[ADDR_BITS-1:0]), .in_data({row_winner, row_max_out}),
        .taps(col_taps));

    reg        out_valid_d = 1'b0, out_last_d = 1'b0;
    reg [10:0] out_x_d = 11'd0, out_y_d = 11'd0;
    always @(posedge clk) begin
        if (rst || clear) begin
            out_valid_d <= 1'b0; out_last_d <= 1'b0;
        end else if (ce) begin
            out_valid_d <= col_pos_valid; out_last_d <= col_pos_last;
        end
        if (ce) begin
            out_x_d <= col_pos_x; out_y_d <= col_pos_y;
        end
    end

    // Tap k lies reach - k rows below the centre, at row base - k: the same masks as for the row.
    wire [11:0] col_base = {1'b0, out_y_d} + {9'd0, reach};
    wire [12:0] col_base_next = {1'b0, col_base} + 13'd1;
    wire [12:0] col_excess = col_base_next - {2'b00, height};         // base + 1 - height
    wire [TAPS-1:0] col_not_above = (col_base >= 12'd14) ? {TAPS{1'b1}}
                                  : ~({TAPS{1'b1}} << (col_base[3:0] + 4'd1));
    wire [TAPS-1:0] col_not_below = (col_base_next <= {2'b00, height}) ? {TAPS{1'b1}}
                                  : (col_excess >= 13'd15) ? {TAPS{1'b0}}
                                  : ({TAPS{1'b1}} << col_excess[3:0]);
    wire [TAPS-1:0] col_counts = tap_inside & col_not_above & col_not_below;
    wire [KEY_BITS:0]   col_word [0:TAPS-1];
    wire [KEY_BITS-1:0] col_chain [0:TAPS-1] /*verilator split_var*/;   // maximum over taps 0..t
    generate
        for (t = 0; t < TAPS; t = t + 1) begin : col_rows
            assign col_word[t] = col_taps[t*(KEY_BITS+1) +: KEY_BITS+1];
            wire [KEY_BITS-1:0] candidate = col_counts[t] ? col_word[t][KEY_BITS-1:0]
                                                          : {KEY_BITS{1'b0}};
            if (t == 0) begin : first
                assign col_chain[t] = candidate;
            end else begin : next
                assign col_chain[t] = (candidate > col_chain[t - 1]) ? candidate : col_chain[t - 1];
            end
        end
    endgenerate
    wire [KEY_BITS-1:0] col_max = col_chain[TAPS - 1];
    wire [KEY_BITS:0]  col_centre = col_word[{1'b0, reach}];

    always @(posedge clk) begin
        if (rst || clear) begin
            corner_valid <= 1'b0; out_last <= 1'b0;
        end else if (ce) begin
            corner_valid <= out_valid_d && col_centre[KEY_BITS] &&
                            (col_centre[KEY_BITS-1:0] == col_max);
            out_last <= out_last_d;
        end
        if (ce) begin
            corner_x <= out_x_d;
            corner_y <= out_y_d;
            corner_r <= {1'b0, col_centre[KEY_BITS-1:INDEX_BITS]};
        end
    end

    // Position outputs and bits this module has no use for (Verilator ignores *unused* names).
    wire unused = &{1'b0, row_in_col, row_pos_y, col_active, col_in_index, col_pos_first,
                    in_map[31], row_in_index[21], row_pos_last, col_in_col[10]};
endmodule
