// Colour Harris corner core: stage 1, stage 2, threshold and NMS behind one input stream and
// clock-enable stalls. `pass` selects what runs between `start` and `done`:
//   0 FUSED : pixels -> stage 1 -> stage 2 (the store is stage 2's line buffers) -> R, map, corners
//   1 STAGE1: pixels -> store words (W*H in raster order, zero borders included)
//   2 STAGE2: store words -> R, map, corners
// Input: in_data carries an RGB555 pixel in [14:0] (FUSED, STAGE1) or a store word
// {Gxy, Gyy, Gxx} (STAGE2). The core takes it on a cycle when in_ready and in_valid are both high;
// when in_ready is high and in_valid low the whole core stalls for that cycle. Outputs have only a
// valid: the consumer takes every one. Configuration is latched at start; width 1..MAX_WIDTH,
// height 1..2047, nms_window 4..8, threshold 0..2^31-1 (the driver checks the ranges).
// Simulation variants: defining HARRIS_WITHOUT_STAGE1 leaves stage 1 out (for STAGE2 passes),
// HARRIS_WITHOUT_STAGE2 stage 2 and the NMS (for STAGE1 passes). A variant gives the same outputs as
// the whole core on the passes it can run; the simulation builds one per split pass so a clock
// evaluates only the part the pass uses (Verilator evaluates a frozen part's logic anyway). Macros,
// not a generate block, so the whole core's hierarchy (stage1, stage2, nms) stays as it is.
module harris_core #(
    parameter integer MAX_WIDTH = 640,
    parameter integer ADDR_BITS = 10
) (
    input  wire        clk,
    input  wire        rst,
    input  wire [10:0] cfg_width,
    input  wire [10:0] cfg_height,
    input  wire [31:0] cfg_threshold,
    input  wire [3:0]  cfg_nms_window,
    input  wire [1:0]  cfg_pass,
    input  wire        start,
    output reg         busy = 1'b0,
    output wire        done,
    output wire        in_ready,
    input  wire        in_valid,
    input  wire [47:0] in_data,
    output wire        store_valid,
    output wire [47:0] store_word,
    output wire        response_valid,
    output wire [31:0] response,
    output wire        map_valid,
    output wire [31:0] map_word,
    output wire        corner_valid,
    output wire [10:0] corner_x,
    output wire [10:0] corner_y,
    output wire [31:0] corner_r
);
    localparam [1:0] PASS_FUSED = 2'd0, PASS_STAGE1 = 2'd1, PASS_STAGE2 = 2'd2;

    reg [10:0] width = 11'd0, height = 11'd0;
    reg [31:0] threshold = 32'd0;
    reg [3:0]  nms_window = 4'd4;
    reg [1:0]  pass = PASS_FUSED;
    reg [21:0] pixel_count = 22'd0;
    reg [21:0] taken = 22'd0;        // inputs consumed in this pass
    reg        advanced = 1'b0;      // the last clock was an enabled one: outputs are fresh

    // A new pass may start in the cycle that shows `done`, so back-to-back passes lose no clock.
    wire begin_pass = start && (!busy || done);
    wire wants_input = busy && (taken != pixel_count);
    wire ce = busy && (!wants_input || in_valid);
    wire take = wants_input && in_valid;
    // Parts a pass does not use stay frozen: same results, and the simulation skips them.
    wire ce_stage1 = ce && (pass != PASS_STAGE2);
    wire ce_stage2 = ce && (pass != PASS_STAGE1);
    wire first_input = take && (taken == 22'd0);
    assign in_ready = wants_input;

    // Stage 1.
    wire [47:0] s1_word;
    wire s1_valid, s1_first, s1_last;
`ifndef HARRIS_WITHOUT_STAGE1
    harris_stage1 #(.MAX_WIDTH(MAX_WIDTH), .ADDR_BITS(ADDR_BITS)) stage1 (
        .clk(clk), .rst(rst), .ce(ce_stage1), .clear(begin_pass), .width(width), .height(height),
        .in_pixel(take ? in_data[14:0] : 15'd0), .in_first(first_input && pass != PASS_STAGE2),
        .store_word(s1_word), .out_valid(s1_valid), .out_first(s1_first), .out_last(s1_last));
`else
    assign s1_word = 48'd0;
    assign s1_valid = 1'b0;
    assign s1_first = 1'b0;
    assign s1_last = 1'b0;
    wire unused_stage1 = &{1'b0, ce_stage1};
`endif

    // Stage 2: fed by stage 1 (FUSED) or by the input (STAGE2). Then non-maximum suppression over the map.
    wire from_input = (pass == PASS_STAGE2);
    wire [47:0] s2_in = from_input ? (take ? in_data : 48'd0) : s1_word;
    wire s2_in_first = from_input ? first_input : (s1_first && pass == PASS_FUSED);
    wire [31:0] s2_response, s2_map;
    wire s2_valid, s2_first, s2_last;
    wire nms_valid, nms_last;
    wire [10:0] nms_x, nms_y;
    wire [31:0] nms_r;
`ifndef HARRIS_WITHOUT_STAGE2
    harris_stage2 #(.MAX_WIDTH(MAX_WIDTH), .ADDR_BITS(ADDR_BITS)) stage2 (
        .clk(clk), .rst(rst), .ce(ce_stage2), .clear(begin_pass), .width(width), .height(height),
        .threshold(threshold), .in_store_word(s2_in), .in_first(s2_in_first),
        .response(s2_response), .map_word(s2_map),
        .out_valid(s2_valid), .out_first(s2_first), .out_last(s2_last));
    harris_nms #(.MAX_WIDTH(MAX_WIDTH), .ADDR_BITS(ADDR_BITS)) nms (
        .clk(clk), .rst(rst), .ce(ce_stage2), .clear(begin_pass), .width(width), .height(height),
        .pixel_count(pixel_count), .window(nms_window), .in_map(s2_map), .in_first(s2_first),
        .corner_valid(nms_valid), .corner_x(nms_x), .corner_y(nms_y), .corner_r(nms_r),
        .out_last(nms_last));
`else
    assign s2_response = 32'd0;
    assign s2_map = 32'd0;
    assign s2_valid = 1'b0;
    assign s2_first = 1'b0;
    assign s2_last = 1'b0;
    assign nms_valid = 1'b0;
    assign nms_last = 1'b0;
    assign nms_x = 11'd0;
    assign nms_y = 11'd0;
    assign nms_r = 32'd0;
    wire unused_stage2 = &{1'b0, ce_stage2, s2_in, s2_in_first, s2_first, threshold, nms_window};
`endif

    wire final_last = (pass == PASS_STAGE1) ? s1_last : nms_last;
    assign done = busy && advanced && final_last;

    always @(posedge clk) begin
        if (rst) begin
            busy <= 1'b0;
            taken <= 22'd0;
            advanced <= 1'b0;
        end else begin
            advanced <= ce;
            if (begin_pass) begin
                busy <= 1'b1;
                taken <= 22'd0;
                width <= cfg_width;
                height <= cfg_height;
                threshold <= cfg_threshold;
                nms_window <= cfg_nms_window;
                pass <= cfg_pass;
                pixel_count <= {11'd0, cfg_width} * {11'd0, cfg_height};
            end else begin
                if (take) taken <= taken + 22'd1;
                if (done) busy <= 1'b0;
            end
        end
    end

    assign store_valid = advanced && s1_valid;
    assign store_word = s1_word;
    assign response_valid = advanced && s2_valid;
    assign response = s2_response;
    assign map_valid = advanced && s2_valid;
    assign map_word = s2_map;
    assign corner_valid = advanced && nms_valid;
    assign corner_x = nms_x;
    assign corner_y = nms_y;
    assign corner_r = nms_r;

    wire unused = &{1'b0, s2_last};  // the pass ends at the NMS's last output, not stage 2's
endmodule
