// The control flags of a datapath pipeline riding along with its data: valid, first, last and
// interior enter with the window; `interior` comes out DEPTH - 2 enabled clocks later (it decides
// whether the stage writes its result or 0), and valid, first, last one clock after that as
// `out_flags`, aligned with the stage's output register.
module harris_flag_delay #(
    parameter integer DEPTH = 13
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       clear,
    input  wire       ce,
    input  wire       in_valid,
    input  wire       in_first,
    input  wire       in_last,
    input  wire       in_interior,
    output wire       interior,
    output reg  [2:0] out_flags = 3'd0
);
    // Packed 4 bits a stage: valid, first, last, interior.
    reg [4*(DEPTH-1)-1:0] flags = {4*(DEPTH-1){1'b0}};
    wire [3:0] flags_out = flags[4*(DEPTH-2) +: 4];
    assign interior = flags_out[3];
    always @(posedge clk) begin
        if (rst || clear) begin
            flags <= {4*(DEPTH-1){1'b0}};
            out_flags <= 3'd0;
        end else if (ce) begin
            flags <= {flags[4*(DEPTH-2)-1:0], in_interior, in_last, in_first, in_valid};
            out_flags <= flags_out[2:0];
        end
    end
endmodule
