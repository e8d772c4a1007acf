// Stage 2 with its line buffers of 48-bit store words: the store stream in, R and the thresholded
// map word out, both W*H in raster order. Lag: 2*width + 2 slots plus 17 cycles (line-buffer read,
// window register, 15 pipeline stages).
module harris_stage2 #(
    parameter integer MAX_WIDTH = 640,
    parameter integer ADDR_BITS = 10
) (
    input  wire               clk,
    input  wire               rst,
    input  wire               ce,
    input  wire               clear,
    input  wire [10:0]        width,
    input  wire [10:0]        height,
    input  wire [31:0]        threshold,
    input  wire [47:0]        in_store_word,
    input  wire               in_first,
    output wire signed [31:0] response,
    output wire signed [31:0] map_word,
    output wire               out_valid,
    output wire               out_first,
    output wire               out_last
);
    wire [239:0] column;
    wire win_valid, win_first, win_last, win_interior;
    harris_window5 #(.DATA_BITS(48), .MAX_WIDTH(MAX_WIDTH), .ADDR_BITS(ADDR_BITS)) store (
        .clk(clk), .rst(rst), .ce(ce), .clear(clear), .width(width), .height(height),
        .in_data(in_store_word), .in_first(in_first), .column(column),
        .win_valid(win_valid), .win_first(win_first), .win_last(win_last),
        .win_interior(win_interior));
    harris_stage2_datapath datapath (
        .clk(clk), .rst(rst), .ce(ce), .clear(clear), .column(column), .threshold(threshold),
        .in_valid(win_valid), .in_first(win_first), .in_last(win_last), .in_interior(win_interior),
        .response(response), .map_word(map_word),
        .out_valid(out_valid), .out_first(out_first), .out_last(out_last));
endmodule
