// Stage 1 with its line buffers: an RGB555 raster stream in (one pixel per enabled cycle), the
// store-word stream out (W*H words in raster order, zero on the two-pixel border). The output lags
// the input by 2*width + 2 slots (window centre) plus 15 cycles (line-buffer read, window
// register, 13 pipeline stages).
module harris_stage1 #(
    parameter integer MAX_WIDTH = 640,
    parameter integer ADDR_BITS = 10
) (
    input  wire        clk,
    input  wire        rst,
    input  wire        ce,
    input  wire        clear,
    input  wire [10:0] width,
    input  wire [10:0] height,
    input  wire [14:0] in_pixel,
    input  wire        in_first,
    output wire [47:0] store_word,
    output wire        out_valid,
    output wire        out_first,
    output wire        out_last
);
    wire [74:0] column;
    wire win_valid, win_first, win_last, win_interior;
    harris_window5 #(.DATA_BITS(15), .MAX_WIDTH(MAX_WIDTH), .ADDR_BITS(ADDR_BITS)) pixels (
        .clk(clk), .rst(rst), .ce(ce), .clear(clear), .width(width), .height(height),
        .in_data(in_pixel), .in_first(in_first), .column(column),
        .win_valid(win_valid), .win_first(win_first), .win_last(win_last),
        .win_interior(win_interior));
    harris_stage1_datapath datapath (
        .clk(clk), .rst(rst), .ce(ce), .clear(clear), .column(column),
        .in_valid(win_valid), .in_first(win_first), .in_last(win_last), .in_interior(win_interior),
        .store_word(store_word), .out_valid(out_valid), .out_first(out_first), .out_last(out_last));
endmodule
